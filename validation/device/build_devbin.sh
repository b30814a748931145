#!/usr/bin/env bash
# Builds the device binaries on the project machine (nvcc for sm_90, no VTK: the device has no VTK; HDF5 1.10's
# soname is the same there), strips them and copies them under devbin/ (ignored by git; name it in the device call's
# carry). ~12 min on 2 cores. Layout: devbin/cuda (float: benchmark, problems, a few tests), devbin/double
# (benchmark), devbin/cpu (benchmark and problems, for the CPU/GPU agreement and the 16-core set); devbin/*/COMMIT
# names the commit (with "+dirty" when the tree had changes).
#   validation/device/build_devbin.sh [PARTS="cuda double cpu"] [JOBS=2]
set -euo pipefail
PARTS="${PARTS:-cuda double cpu}"
JOBS="${JOBS:-2}"
commit="$(git rev-parse --short HEAD)$(git diff --quiet HEAD -- . ':!devbin' || echo +dirty)"
PROBLEMS="gransph_column_collapse gransph_static_bed gransph_dam_break gransph_hydrostatic gransph_poiseuille gransph_dry_collapse"
TESTS="test_hydrostatic test_neighbours test_static_bed test_column_collapse test_conservation"
copy() {  # build-dir dest targets...
  local b=$1 d=$2; shift 2
  for t in "$@"; do
    f=$(find "$b" -name "$t" -type f -perm -u+x | head -1)
    [ -n "$f" ] || { echo "missing $t in $b" >&2; exit 1; }
    rel=${f#"$b"/}
    mkdir -p "$d/$(dirname "$rel")"
    cp "$f" "$d/$rel"
    strip "$d/$rel"
  done
  echo "$commit" > "$d/COMMIT"
}
cfg() {  # build-dir extra cmake args...
  local b=$1; shift
  [ -f "$b/CMakeCache.txt" ] || cmake -S . -B "$b" -DCMAKE_BUILD_TYPE=Release -DGRANSPH_WITH_VTK=OFF \
    -DGRANSPH_BUILD_VALIDATION=OFF "$@" > /dev/null
}
for part in $PARTS; do
  case $part in
    cuda)
      cfg build-devcuda -DGRANSPH_BACKEND=cuda -DCMAKE_CUDA_ARCHITECTURES=90 -DGRANSPH_BUILD_TESTS=ON
      cmake --build build-devcuda -j "$JOBS" --target gransph_bench $PROBLEMS $TESTS
      rm -rf devbin/cuda && copy build-devcuda devbin/cuda gransph_bench $PROBLEMS $TESTS ;;
    double)
      cfg build-devcuda-double -DGRANSPH_BACKEND=cuda -DCMAKE_CUDA_ARCHITECTURES=90 -DGRANSPH_REAL=double \
        -DGRANSPH_BUILD_TESTS=OFF
      cmake --build build-devcuda-double -j "$JOBS" --target gransph_bench
      rm -rf devbin/double && copy build-devcuda-double devbin/double gransph_bench ;;
    cpu)
      cfg build-devcpu -DGRANSPH_BACKEND=cpu -DGRANSPH_BUILD_TESTS=OFF
      cmake --build build-devcpu -j "$JOBS" --target gransph_bench $PROBLEMS
      rm -rf devbin/cpu && copy build-devcpu devbin/cpu gransph_bench $PROBLEMS ;;
    *) echo "unknown part $part" >&2; exit 2 ;;
  esac
done
du -sh devbin
