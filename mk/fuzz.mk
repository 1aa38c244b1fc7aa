# Fuzzing with libFuzzer (clang): one target per reader, each run for FUZZ_SECONDS.
# Crashes are written to build/fuzz/<target>/ ; add their inputs to tests/bad/.
#   make fuzz FUZZ_SECONDS=60
.PHONY: fuzz
FUZZ_SECONDS ?= 30
FUZZ_CXX ?= clang++
FUZZ_FLAGS := -std=c++20 -g -O1 -fopenmp -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=undefined -Ilib
FUZZ_LIB := $(filter-out lib/core/cli.cpp,$(wildcard lib/core/*.cpp lib/io/*.cpp lib/dem/*.cpp))
FUZZ_TARGETS := $(patsubst tests/fuzz/%.cpp,build/fuzz/%,$(wildcard tests/fuzz/fuzz_*.cpp))
build/fuzz/%: tests/fuzz/%.cpp $(FUZZ_LIB) $(wildcard lib/core/*.hpp lib/io/*.hpp lib/dem/*.hpp)
	@bash scripts/deps.sh --fuzz
	@mkdir -p $(@D)
	$(FUZZ_CXX) $(FUZZ_FLAGS) $< $(FUZZ_LIB) -o $@
fuzz: $(FUZZ_TARGETS)
	@for t in $(FUZZ_TARGETS); do \
	  name=$$(basename $$t); mkdir -p build/fuzz/$$name.corpus build/fuzz/$$name.crashes; \
	  seeds=tests/fuzz/seeds/$$name; \
	  echo "fuzz: $$name for $(FUZZ_SECONDS) s"; \
	  $$t -max_total_time=$(FUZZ_SECONDS) -max_len=16384 -artifact_prefix=build/fuzz/$$name.crashes/ \
	      build/fuzz/$$name.corpus $$( [ -d $$seeds ] && echo $$seeds ) 2>&1 | grep -E '^(#[0-9]+ +DONE|==[0-9]+==|SUMMARY|Done)' || true; \
	  ls build/fuzz/$$name.crashes | grep -q . && { echo "fuzz: $$name found crashes in build/fuzz/$$name.crashes" >&2; exit 1; } || true; \
	done
