# DEM engine: benchmark (not a test). Samples are prepared once into build/bench.
.PHONY: bench-md
bench-md: tools
	bash bench/md.sh $(BIN) build/bench bench/results/md.txt 3
bench: bench-md

# The engine's kernels need sqrt without errno handling to vectorise (results are unchanged).
$(B)/lib/dem/%.o: CXXFLAGS_ALL += -fno-math-errno
