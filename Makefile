# gran: one non-recursive Makefile. Builds lib/ into one archive, one binary per
# tools/*.cpp, the unit tests, and includes the figure pipelines.
#
#   make              release tools in bin/ (-O3, tuned for this machine)
#   make PORTABLE=1   the same without -march=native (results are bit-identical)
#   make test         unit + golden + bad-input tests (SAN=1: under ASan/UBSan)
#   make deps         install the Debian packages the project needs
#   make bench        benchmarks; make figures: every figure (SCALE=quick|paper, or
#                     STUDY=FILE: a study file, studies/*.mk)

SHELL := bash
.SHELLFLAGS := -eu -o pipefail -c
.DELETE_ON_ERROR:
.SECONDARY:
.DEFAULT_GOAL := all

VERSION := $(shell cat VERSION 2>/dev/null || echo 0.0.0)
CXX ?= g++
ifeq ($(CXX),c++)
CXX := g++
endif

ifeq ($(SAN),1)
CONFIG := asan
OPTFLAGS := -O1 -g -fno-omit-frame-pointer -fsanitize=address,undefined -fno-sanitize-recover=undefined
BIN := build/asan/bin
else ifeq ($(DEBUG),1)
CONFIG := debug
OPTFLAGS := -O0 -g
BIN := build/debug/bin
else
CONFIG := release
ifeq ($(PORTABLE),1)
CONFIG := portable
OPTFLAGS := -O3
BIN := build/portable/bin
else
# -ffp-contract=off keeps the native build bit-identical to the portable one (no FMA contraction).
OPTFLAGS := -O3 -march=native -ffp-contract=off
BIN := bin
endif
endif

B := build/$(CONFIG)
WARN := -Wall -Wextra -Wpedantic -Wno-unused-parameter
# -Werror only in CI, and not for the sanitizer build: GCC 12's -O1 sanitizer
# instrumentation raises false -Wmaybe-uninitialized warnings inside libstdc++.
ifeq ($(CI)$(SAN),true)
WARN += -Werror
endif
CPPFLAGS_ALL := -Ilib -isystem /usr/include/eigen3 -DGRAN_VERSION='"$(VERSION)"'
CXXFLAGS_ALL := -std=c++20 -fopenmp $(OPTFLAGS) $(WARN) -MMD -MP $(CXXFLAGS)
LDLIBS_ALL := -fopenmp -lboost_program_options -lnlopt -lgmp -lmpfr $(LDLIBS)

LIB_SRC := $(sort $(wildcard lib/*/*.cpp))
LIB_OBJ := $(LIB_SRC:%.cpp=$(B)/%.o)
TOOL_SRC := $(sort $(wildcard tools/*.cpp))
TOOLS := $(TOOL_SRC:tools/%.cpp=$(BIN)/%)
TEST_SRC := $(sort $(wildcard tests/unit/*.cpp))
TEST_OBJ := $(TEST_SRC:%.cpp=$(B)/%.o)
UNIT := $(B)/unit_tests
ARCHIVE := $(B)/libgran.a

.PHONY: all tools deps check-deps test unit golden golden-update bad meta interop test-slow clean docs docs-check
all: tools
tools: $(TOOLS)

# Every build first makes sure the packages are there (installs them when root).
DEPS_STAMP := build/.deps-ok
$(DEPS_STAMP): scripts/deps.sh
	@bash scripts/deps.sh --check-or-install
	@mkdir -p build && touch $@
check-deps: $(DEPS_STAMP)
deps:
	@bash scripts/deps.sh --install

# CGAL translation units (named *_cgal.cpp) need IEEE rounding-mode awareness.
$(B)/%_cgal.o: CXXFLAGS_ALL += -frounding-math
# Eigen's vectorised kernels trip GCC 12's -Wmaybe-uninitialized (false positives inside
# its AVX-512 intrinsics); silenced in the translation units that use Eigen only.
EIGEN_UNITS := $(B)/lib/scaling/collapse.o $(B)/lib/scaling/bayes.o
$(EIGEN_UNITS): CXXFLAGS_ALL += -Wno-maybe-uninitialized
$(B)/%.o: %.cpp | $(DEPS_STAMP)
	@mkdir -p $(@D)
	$(CXX) $(CPPFLAGS_ALL) $(CXXFLAGS_ALL) -c $< -o $@

# The archive and the test binary also depend on the list of their objects, so a
# source file that appears (a merge, a new module) relinks even when its object is old.
define record_list
$(shell mkdir -p $(B) && { echo '$(2)' | cmp -s - $(1) || echo '$(2)' > $(1); })
endef
$(call record_list,$(B)/lib-objects.list,$(LIB_OBJ))
$(call record_list,$(B)/test-objects.list,$(TEST_OBJ))

$(ARCHIVE): $(LIB_OBJ) $(B)/lib-objects.list
	@mkdir -p $(@D)
	rm -f $@ && ar rcs $@ $(LIB_OBJ)

# Linked beside the tool, then renamed over it: a pipeline still running while the
# tools are rebuilt never starts a half-written binary.
$(BIN)/%: $(B)/tools/%.o $(ARCHIVE)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_ALL) $< $(ARCHIVE) $(LDLIBS_ALL) -o $@.tmp.$$$$ && mv -f $@.tmp.$$$$ $@

# Benchmark programs: one bench/NAME.cpp each, linked against the archive.
$(B)/bench/%: $(B)/bench/%.o $(ARCHIVE)
	@mkdir -p $(@D)
	$(CXX) $(CXXFLAGS_ALL) $< $(ARCHIVE) $(LDLIBS_ALL) -o $@

$(UNIT): $(TEST_OBJ) $(ARCHIVE) $(B)/test-objects.list
	$(CXX) $(CXXFLAGS_ALL) $(TEST_OBJ) $(ARCHIVE) $(LDLIBS_ALL) -o $@

# Sanitizer reports must not pass for an expected exit 1.
export ASAN_OPTIONS := exitcode=99:detect_leaks=0
export UBSAN_OPTIONS := exitcode=98:print_stacktrace=1:halt_on_error=1

TEST_THREADS ?= 2
test: unit golden bad meta interop pipe-test docs-check
unit: $(UNIT)
	OMP_NUM_THREADS=$(TEST_THREADS) $(UNIT) --order decl
test-slow: $(UNIT)
	$(UNIT) '[slow]'
golden: tools
	bash tests/run_cases.sh $(BIN) tests/golden
bad: tools
	bash tests/run_cases.sh $(BIN) tests/bad
meta: tools
	bash tests/meta_check.sh $(BIN)
# Other programs reading what the tools write (ASE; the test packages of scripts/deps.sh).
interop: tools
	@bash scripts/deps.sh --test
	for t in tests/interop_*.sh; do bash "$$t" $(BIN); done
# docs/results.md and the README's generated blocks, made from the committed results;
# docs-check tests the generator and fails when a committed document is stale.
docs:
	bash scripts/results-doc.sh --write
docs-check:
	bash scripts/results-doc.test.sh
	bash scripts/results-doc.sh --check
# Regenerate the expected outputs of every golden case, then show what changed.
golden-update: tools
	bash tests/run_cases.sh --update $(BIN) tests/golden
	git diff --stat -- tests/golden

clean:
	rm -rf build bin

-include $(wildcard mk/*.mk)
-include $(wildcard pipelines/*.mk)
-include $(wildcard $(B)/bench/*.d)
-include $(LIB_OBJ:.o=.d) $(TEST_OBJ:.o=.d) $(TOOL_SRC:tools/%.cpp=$(B)/tools/%.d)
