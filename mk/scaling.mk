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
