// The numerical part of the dense-block LU (block_lu.hpp), compiled once per instruction set
// (engine/base/isa.hpp) from block_lu_isa.inc into block_lu_<isa>.cpp, each copy in its own
// namespace ancf::block_lu::<isa>. Plain arrays only, as the copies share no template.
#pragma once

#include <cstdint>

namespace ancf::block_lu {

using Int = std::int64_t;

// Largest block: a longer run of equal columns is split, so that the dense kernels stay small.
inline constexpr Int kMaxBlock = 48;

// A dense block of the factorization: column-major at data[offset], leading dimension ld (the
// block LU's own layout, or a sparse matrix's values when it factorizes them in place).
struct Block {
  Int offset;
  Int ld;
};

// The layout of a factorization in one array data. Per elimination step k: its block's first
// unknown first[k] and size size[k]; the later steps its L column and U row touch,
// later[struct_begin[k] ... struct_begin[k + 1]) ascending; its diagonal block diag[k]
// (size x size); per later step a (an index into later): the L block lower[a] (rows of the later
// step, columns of k) and the U block upper[a] (rows of k, columns of the later step); the
// targets of the Schur products of the pairs of its later steps, row-major, from
// targets[target_begin[k]].
struct Plan {
  Int steps;
  const Int* first;
  const Int* size;
  const Int* struct_begin;
  const Int* later;
  const Block* diag;
  const Block* lower;
  const Block* upper;
  const Int* target_begin;
  const Block* targets;
  double max_multiplier;  // largest |entry| of L accepted, relative to the row scales
};

// Factorizes data (the matrix, laid out by the plan) in place, inverting each diagonal block by
// an LU with partial pivoting (block_lu_isa.inc); false for a zero or non-finite pivot or a
// multiplier past the bound: |L_il| r_l <= plan.max_multiplier r_i for the row scales r
// (row_scale, the largest |entry| of each row of the matrix), so that the bound holds for the
// row-scaled matrix whatever the rows' units.
using FactorFunction = bool (*)(const Plan& plan, double* data, const double* row_scale);
// x <- A^-1 x with the factors.
using SolveFunction = void (*)(const Plan& plan, const double* data, double* x);

struct Copy {
  FactorFunction factor;
  SolveFunction solve;
};

}  // namespace ancf::block_lu
