# DEM engine: benchmark (not a test). Samples are prepared once into build/bench.
.PHONY: bench-md
bench-md: tools $(B)/bench/stability
	bash bench/md.sh $(BIN) $(B)/bench/stability build/bench bench/results/md.txt 5
bench: bench-md

# gran-biaxial against LAMMPS on the same packing (issue 12). Not part of `make bench`
# nor of `make deps`: `make deps-bench` installs Debian's lammps first.
.PHONY: bench-lammps deps-bench
deps-bench:
	@bash scripts/deps.sh --bench
bench-lammps: tools
	@command -v lmp >/dev/null || { echo "bench-lammps: lmp not found: run 'make deps-bench'" >&2; exit 1; }
	bash bench/lammps.sh $(BIN) build/bench bench/results/lammps.txt 3

# The engine's kernels need sqrt without errno handling to vectorise, and without trapping
# math to if-convert the pair kernel's selects where the vectors have no masks (AVX2, SSE2:
# with trapping math GCC kept that loop scalar there, 1.5 times slower on an AVX2 EPYC).
# Neither changes a result: no code reads errno or the floating-point exception flags.
$(B)/lib/dem/%.o: CXXFLAGS_ALL += -fno-math-errno -fno-trapping-math
