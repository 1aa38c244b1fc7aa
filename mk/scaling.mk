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
# fitted) x COVERAGE_SEEDS ensembles for Houdayer-Hartmann (480 ensembles, about 5 CPU
# minutes), the same fits with ec fitted judged by their one- and two-sigma intervals
# (gran-collapse's # interval lines; 240 more, about 3 minutes), and x COVERAGE_BAYES_SEEDS
# for the slower Bayesian method (120, about 4 more), into bench/results/coverage.txt.
# Seeds 1..COVERAGE_SEEDS: the error rule was chosen on seeds 1001-1040
# (docs/scaling.md), so this table is its validation.
.PHONY: bench-coverage
COVERAGE_SEEDS ?= 40
COVERAGE_BAYES_SEEDS ?= 10
bench-coverage: $(B)/bench/coverage
	{ $(B)/bench/coverage --seeds $(COVERAGE_SEEDS) --method hh; echo; \
	  $(B)/bench/coverage --seeds $(COVERAGE_SEEDS) --method hh --only fitted --intervals; echo; \
	  $(B)/bench/coverage --seeds $(COVERAGE_BAYES_SEEDS) --method bayes; echo; } > bench/results/coverage.txt.tmp
	mv bench/results/coverage.txt.tmp bench/results/coverage.txt
	cat bench/results/coverage.txt
