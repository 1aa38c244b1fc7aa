# Benchmark of the configuration formats (DESIGN section 6): read/write times at N = 45 000.
.PHONY: bench-io
bench-io: $(B)/bench/bench_io
	@mkdir -p bench/results
	$(B)/bench/bench_io 45000 21 > bench/results/io.txt
	@cat bench/results/io.txt
