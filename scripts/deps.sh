#!/usr/bin/env bash
# Checks for the Debian packages the project needs; installs them when run as
# root (--install always tries, --check-or-install only when something is missing).
set -euo pipefail
PACKAGES=(g++ make libeigen3-dev libcgal-dev libgmp-dev libmpfr-dev libboost-program-options-dev
          catch2 libnlopt-cxx-dev gnuplot-nox numdiff time bc)
missing() {
    local m=()
    [ -f /usr/include/eigen3/Eigen/Core ] || m+=(libeigen3-dev)
    [ -f /usr/include/CGAL/Delaunay_triangulation_2.h ] || m+=(libcgal-dev)
    compgen -G "/usr/include/*gmp.h" >/dev/null || compgen -G "/usr/include/*/gmp.h" >/dev/null || m+=(libgmp-dev)
    [ -f /usr/include/mpfr.h ] || m+=(libmpfr-dev)
    [ -f /usr/include/boost/program_options.hpp ] || m+=(libboost-program-options-dev)
    [ -f /usr/include/catch2/catch.hpp ] || m+=(catch2)
    [ -f /usr/include/nlopt.hpp ] || m+=(libnlopt-cxx-dev)
    command -v gnuplot >/dev/null || m+=(gnuplot-nox)
    command -v numdiff >/dev/null || m+=(numdiff)
    [ -x /usr/bin/time ] || m+=(time)   # the benchmarks' CPU times
    command -v bc >/dev/null || m+=(bc)
    command -v g++ >/dev/null || m+=(g++)
    echo "${m[@]:-}"
}
# Test-only packages (`make test` runs --test): interop checks that skip, with a note,
# where these are missing and cannot be installed.
TEST_PACKAGES=(python3-ase python3-vtk9)
test_missing() {
    local m=()
    local py=python3
    [ -x /usr/bin/python3 ] && py=/usr/bin/python3   # Debian's interpreter, which sees python3-ase
    "$py" -c 'import ase.io' 2>/dev/null || m+=(python3-ase)   # tests/interop_ase.sh
    "$py" -c 'import vtkmodules.vtkIOXML' 2>/dev/null || m+=(python3-vtk9)   # tests/interop_vtk.sh
    echo "${m[@]:-}"
}
mode=${1:---check-or-install}
if [ "$mode" = --test ]; then
    need=$(test_missing)
    [ -z "$need" ] && exit 0
    if [ "$(id -u)" = 0 ]; then
        echo "deps: installing the test packages ${TEST_PACKAGES[*]}" >&2
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${TEST_PACKAGES[@]}" >&2 ||
            { apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${TEST_PACKAGES[@]}" >&2; } ||
            echo "deps: could not install ${TEST_PACKAGES[*]}; the interop tests will be skipped" >&2
    else
        echo "deps: optional test packages missing: $need (apt-get install ${TEST_PACKAGES[*]}); their tests are skipped" >&2
    fi
    exit 0
fi
if [ "$mode" = --bench ]; then
    # Only for `make bench-lammps`: Debian's LAMMPS (binary lmp, GRANULAR package) and mpirun.
    command -v lmp >/dev/null && command -v mpirun >/dev/null && exit 0
    if [ "$(id -u)" = 0 ]; then
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends lammps openmpi-bin >&2
    else
        echo "deps: the LAMMPS benchmark needs: apt-get install lammps openmpi-bin" >&2; exit 1
    fi
    exit 0
fi
if [ "$mode" = --slurm ]; then
    # `make deps-slurm`, and `make test-slurm` first: a real Slurm for the cluster routes'
    # test (tests/slurm_test.sh starts a private one; no service is enabled or started).
    SLURM_PACKAGES=(slurmctld slurmd slurm-client munge procps)
    have_slurm() { local t; for t in slurmctld slurmd sbatch srun squeue scancel scontrol sinfo munged mungekey flock ps pgrep; do
        command -v "$t" > /dev/null || [ -x "/usr/sbin/$t" ] || return 1; done; }
    have_slurm && exit 0
    if [ "$(id -u)" = 0 ]; then
        echo "deps: installing ${SLURM_PACKAGES[*]}" >&2
        export DEBIAN_FRONTEND=noninteractive
        apt-get install -y -qq --no-install-recommends "${SLURM_PACKAGES[@]}" >&2 ||
            { apt-get update -qq && apt-get install -y -qq --no-install-recommends "${SLURM_PACKAGES[@]}" >&2; }
        have_slurm || { echo "deps: Slurm still missing after installing ${SLURM_PACKAGES[*]}" >&2; exit 1; }
    else
        echo "deps: Slurm is not installed; as root: apt-get install ${SLURM_PACKAGES[*]}" >&2; exit 1
    fi
    exit 0
fi
if [ "$mode" = --fuzz ]; then
    # Only for `make fuzz`: clang's libFuzzer and sanitizer runtimes.
    command -v clang++ >/dev/null && compgen -G "/usr/lib/llvm-*/lib/clang/*/lib/linux/libclang_rt.fuzzer-x86_64.a" >/dev/null \
        && compgen -G "/usr/lib/llvm-*/lib/libomp.so" >/dev/null && exit 0
    if [ "$(id -u)" = 0 ]; then
        DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends clang libclang-rt-14-dev libomp-dev >&2
    else
        echo "deps: fuzzing needs: apt-get install clang libclang-rt-14-dev libomp-dev" >&2; exit 1
    fi
    exit 0
fi
need=$(missing)
if [ "$mode" = --check-or-install ] && [ -z "$need" ]; then exit 0; fi
if [ "$(id -u)" = 0 ]; then
    echo "deps: installing ${PACKAGES[*]}" >&2
    export DEBIAN_FRONTEND=noninteractive
    apt-get update -qq
    apt-get install -y -qq --no-install-recommends "${PACKAGES[@]}" >&2
    need=$(missing)
    [ -z "$need" ] || { echo "deps: still missing after install: $need" >&2; exit 1; }
else
    echo "deps: missing: ${need:-none}. Run as root:" >&2
    echo "  apt-get install ${PACKAGES[*]}" >&2
    [ -z "$need" ] || exit 1
fi
