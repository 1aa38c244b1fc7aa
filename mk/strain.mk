# Strain analysis: the benchmark generator, `make bench-analysis`, and the shipped samples.
ANALYSIS_GEN := $(B)/bench/analysis_gen
ANALYSIS_STAGES := $(B)/bench/analysis_stages

$(B)/bench/%: $(B)/bench/%.o $(ARCHIVE)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_ALL) $< $(ARCHIVE) $(LDLIBS_ALL) -o $@

-include $(B)/bench/analysis_gen.d $(B)/bench/analysis_stages.d
