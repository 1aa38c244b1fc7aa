# Benchmarks of run time against error and numerical stability (issue 7), and the
# umbrella targets. Tables go to bench/results/; work files to build/bench/.
#   make bench         every benchmark (long: tens of minutes on 2 cores)
#   make bench-quick   a reduced run time/error table and stability report (a few minutes)
.PHONY: bench bench-quick bench-accuracy bench-accuracy-quick bench-stability bench-stability-quick
BENCH_TOOLS := tools $(B)/bench/curve_error $(B)/bench/stability
bench-accuracy: $(BENCH_TOOLS)
	CURVE_ERROR=$(B)/bench/curve_error bash bench/accuracy.sh $(BIN) bench/results/accuracy.txt build/bench/accuracy
	gnuplot -c bench/accuracy.gp bench/results/accuracy.txt bench/results/accuracy.png
bench-accuracy-quick: $(BENCH_TOOLS)
	QUICK=1 N=400 NS=2 CURVE_ERROR=$(B)/bench/curve_error bash bench/accuracy.sh $(BIN) bench/results/accuracy-quick.txt build/bench/accuracy-quick
bench-stability: $(BENCH_TOOLS)
	bash bench/stability.sh $(BIN) $(B)/bench bench/results/stability.txt build/bench/stability
bench-stability-quick: $(BENCH_TOOLS)
	QUICK=1 bash bench/stability.sh $(BIN) $(B)/bench bench/results/stability-quick.txt build/bench/stability
bench: bench-io bench-md bench-analysis bench-accuracy bench-stability
	@echo; echo "bench: tables in bench/results/"; ls -l bench/results
bench-quick: bench-io bench-accuracy-quick bench-stability-quick
	@echo; echo "bench-quick: tables in bench/results/"

# The time step and integrator of the study, chosen on the study's own results:
# the summary keys of SCALE=acc-INTEGRATOR-C against the current default (gear-0.1).
# gear-0.099 is the control: as accurate as the reference but on another chaotic
# trajectory, so its shifts show how far two equally good settings differ.
.PHONY: bench-accuracy-exponents
ACC_SETTINGS ?= verlet-0.3 verlet-0.4 gear-0.15 gear-0.099
bench-accuracy-exponents: tools
	bash bench/accuracy_exponents.sh bench/results/accuracy-exponents.txt gear-0.1 $(ACC_SETTINGS)
