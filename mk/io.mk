# Benchmark of the configuration formats (DESIGN section 6): read/write times at N = 45 000.
.PHONY: bench-io
$(B)/bench_io: $(B)/bench/bench_io.o $(ARCHIVE)
	$(CXX) $(CXXFLAGS_ALL) $^ $(LDLIBS_ALL) -o $@
bench-io: $(B)/bench_io
	@mkdir -p bench/results
	$(B)/bench_io 45000 21 > bench/results/io.txt
	@cat bench/results/io.txt
