# Scaling analysis extras: the slow coverage study of the collapse errors, the
# synthetic ensemble in data_samples/scaling, and a timing of the three tools on it.
.PHONY: scaling-coverage scaling-samples bench-scaling
scaling-coverage: $(UNIT)
	$(UNIT) '[scaling][slow]'
scaling-samples:
	bash data_samples/scaling/make-samples.sh
# Median wall time of 5 runs of each step on the shipped ensemble (6 samples x 6 strains).
bench-scaling: tools
	@BIN=$(BIN) bash data_samples/scaling/bench.sh
# Coverage of the collapse errors on planted families (issue 13; bench/coverage.cpp):
# 12 settings (noise 1, 3, 10 %; homo- and heteroscedastic errors; ec fixed and
# fitted) x COVERAGE_SEEDS ensembles, for each method, into bench/results/coverage.txt.
.PHONY: bench-coverage
COVERAGE_SEEDS ?= 20
bench-coverage: $(B)/bench/coverage
	{ for m in hh bayes; do $(B)/bench/coverage --seeds $(COVERAGE_SEEDS) --method $$m; echo; done; } > bench/results/coverage.txt.tmp
	mv bench/results/coverage.txt.tmp bench/results/coverage.txt
	cat bench/results/coverage.txt
