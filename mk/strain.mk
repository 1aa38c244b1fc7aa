# Strain analysis: the benchmark generator, `make bench-analysis`, and the shipped samples.
ANALYSIS_GEN := $(B)/bench/analysis_gen
ANALYSIS_STAGES := $(B)/bench/analysis_stages

-include $(B)/bench/analysis_gen.d $(B)/bench/analysis_stages.d

# The shipped sample pairs in data_samples/strain (regenerate with `make strain-samples`):
# a.dump/b.dump carry image counters, nb_a.dump/nb_b.dump do not (minimum image);
# both have a box with a non-zero origin that moves and changes size between the frames.
.PHONY: strain-samples
strain-samples: $(ANALYSIS_GEN)
	@mkdir -p data_samples/strain
	$(ANALYSIS_GEN) -n 60 --seed 3 --x0 -12.5 --y0 3.25 --strain 2e-3 --shift 0.37 \
	    data_samples/strain/a.dump data_samples/strain/b.dump
	$(ANALYSIS_GEN) -n 40 --seed 4 --x0 100.25 --y0 -7 --strain 5e-3 --shift -0.6 --no-images \
	    data_samples/strain/nb_a.dump data_samples/strain/nb_b.dump

# `make bench-analysis`: times the analysis pipe at N = 10 000, 45 000, 180 000.
.PHONY: bench-analysis
bench-analysis: tools $(ANALYSIS_GEN) $(ANALYSIS_STAGES)
	@mkdir -p bench/results
	bash bench/analysis.sh $(BIN) $(B)/bench build/bench-analysis > bench/results/analysis.txt.tmp
	mv bench/results/analysis.txt.tmp bench/results/analysis.txt
	@cat bench/results/analysis.txt

# A real pair from the DEM engine (200 grains, eps1 = 0.002, window 1e-4), shipped as
# data_samples/strain/biax_{a,b}.gran: `make strain-biaxial-sample` regenerates it.
.PHONY: strain-biaxial-sample
strain-biaxial-sample: tools
	@tmp=$$(mktemp -d) && trap 'rm -rf "$$tmp"' EXIT && \
	$(BIN)/gran-prepare -n 200 --seed 5 -o $$tmp/p.gran -q && \
	$(BIN)/gran-biaxial $$tmp/p.gran --until 0.0021 --curve $$tmp/curve.txt --snap-at 0.002 --window 1e-4 --snap-dir $$tmp -q && \
	cp $$tmp/0.002_a.gran data_samples/strain/biax_a.gran && cp $$tmp/0.002_b.gran data_samples/strain/biax_b.gran
