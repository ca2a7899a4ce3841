// Threads of the element loops (docs/theory.md §6.3). The elements are cut into chunks of up
// to kChunkElements consecutive elements, and the element loops of the assembly run over colour
// classes of chunks that share no node: within a class every chunk writes its own entries of the
// force vector and of the matrix values, each chunk in element order on one thread, and classes
// are summed in a fixed order. Results are therefore bitwise identical for every thread count.
// Chunks rather than single elements keep a class's writes together in memory: a beam's two
// classes then touch each matrix column once, not twice (alternate elements would).
//   0 (default): automatic, the OpenMP default (OMP_NUM_THREADS, else the hardware threads)
//   n >= 1: n threads
// A colour class with fewer than kMinParallelElements elements runs on the calling thread (the
// fork-join cost of a few microseconds exceeds the work).
#pragma once

namespace ancf {

inline constexpr int kMinParallelElements = 64;
inline constexpr int kChunkElements = 32;

// At most this many threads per hardware thread: more only oversubscribe, and libgomp fails
// (segfaults, aborts or hangs) far above it.
inline constexpr int kThreadsPerHardwareThread = 4;
// kThreadsPerHardwareThread x the hardware threads (at least 1).
int MaxElementThreads();
// Sets the process-wide thread count for assemblies constructed afterwards; throws
// std::invalid_argument for n < 0 or n > MaxElementThreads(). Automatic (0) takes the OpenMP
// default (OMP_NUM_THREADS, else the hardware threads), capped at MaxElementThreads().
void SetElementThreads(int n);
// The requested count (0 = automatic).
int RequestedElementThreads();
// The count an assembly uses: the request resolved (1 when built without OpenMP).
int ResolvedElementThreads();
// Whether the library was built with OpenMP.
bool HaveOpenMp();

}  // namespace ancf
