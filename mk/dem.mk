# DEM engine: benchmark (not a test). Samples are prepared once into build/bench.
.PHONY: bench-md
bench-md: tools
	bash bench/md.sh $(BIN) build/bench bench/results/md.txt 3
bench: bench-md
