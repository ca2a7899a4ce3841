#!/usr/bin/env bash
# The kernels' copies (engine/element/kernel_<isa>.cpp and engine/linalg/block_lu_<isa>.cpp, one
# per instruction set) must share no symbol: the linker keeps one definition of a weak symbol (an
# inline function or a template instantiation) for the whole program, so a copy compiled for
# AVX-512 could end up running in the SSE2 path. Every symbol an object defines must therefore
# name its own copy: ancf::<kernel>::<isa> or Eigen renamed ancf_eigen_<isa> (kernel_isa.inc),
# in its mangled name. Usage: check-kernel-symbols.sh OBJECT... (each named <kernel>_<isa>.cpp.o);
# CTest runs it (test kernel_symbols). Prints each offending symbol and exits 1 when there is one.
set -euo pipefail
bad=0
for object in "$@"; do
  stem=$(basename "$object" .cpp.o)
  isa=${stem##*_}
  kernel=${stem%_*}
  eigen_name="ancf_eigen_$isa"
  kernel_name="${#kernel}$kernel${#isa}$isa"
  count=0
  while read -r _ type name; do
    count=$((count + 1))
    case "$name" in
      *"${#eigen_name}$eigen_name"*) ;;
      *"4ancf$kernel_name"*) ;;
      DW.ref.__gxx_personality_v0) ;;  # a pointer to the one C++ personality routine
      _ZTI* | _ZTS*) ;;  # typeinfo objects and names (UBSan's function checks): data, the same in every copy
      *)
        echo "$object: $type $name ($(c++filt "$name")) is not in ancf::$kernel::$isa or $eigen_name"
        bad=1
        ;;
    esac
  done < <(nm -g --defined-only "$object")
  [ "$count" -gt 0 ] || { echo "$object: defines no symbol"; bad=1; }
done
exit $bad
