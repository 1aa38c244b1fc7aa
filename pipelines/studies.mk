# Studies over scales: each runs one variant scale per setting (pipelines/variants.inc:
# SCALE=BASE_PARAM_VALUE) through its summary, then compares the summaries.
#
#   make sweep PARAM=inertial VALUES="2e-5 5e-5 2e-4 1e-3"   figures/sweep-inertial/
#   make fss                       FSS_SIZES="2500 10000 40000": $(FIG_ROOT)/fss/
#   make systematics               SYS_VARIANTS, the fit choices: bench/results/systematics.txt,
#                                  $(FIG_ROOT)/systematics/
#
# STUDY_BASE (default sys: the paper's physics on 16 samples of 10 000 grains) is the
# base scale; a setting equal to the base's own value is the base itself. Each target
# first prints the estimated CPU time of what is left to do (make pipe-cost per scale),
# prepares the base's samples, runs the scales (make -j runs them side by side, and
# LAUNCH wraps every expensive job as in a single scale), then collects. Everything is
# a file: a second run does nothing, a new value runs only that value; make -n shows
# the plan of every scale.
STUDY_BASE ?= sys
FSS_SIZES ?= 2500 10000 40000
SYS_VARIANTS ?= rattlers_drop-triangles rattlers_drop-grains window_2e-5 window_1e-4 \
    inertial_2e-5 inertial_2e-4 damping_rate
SYS_TABLE ?= bench/results/systematics.txt
STUDY_MAKE = $(MAKE) --no-print-directory LAUNCH='$(LAUNCH)'
# The make that only reads a scale (its value, cost, name check): never under -n,
# which would print its commands instead of running them.
S_ASK = MAKEFLAGS= $(MAKE) -s --no-print-directory OUT_ROOT='$(OUT_ROOT)' FIG_ROOT='$(FIG_ROOT)'
# The summary of a scale (variants and the sys base keep their figures under OUT_ROOT).
s_summary = $(if $(or $(findstring _,$1),$(filter sys,$1)),$(OUT_ROOT)/$1/figures,$(FIG_ROOT)/$1)/summary.txt
# s_scale PARAM,VALUE: the scale of one setting; s_base_value PARAM: the base's own.
s_base_value = $(shell $(S_ASK) SCALE=$(STUDY_BASE) pipe-value PARAM=$1)
s_scale = $(if $(filter $2,$(S_BASE_VALUE_$1)),$(STUDY_BASE),$(STUDY_BASE)_$1_$2)
# Every scale name checked before anything runs (make reads a variant's name and
# stops with a message naming the bad value).
s_check = $(foreach s,$1,$(eval S_ERR := $(shell $(S_ASK) SCALE=$s pipe-check 2>&1 >/dev/null | \
    sed -n 's/.*\*\*\* \(.*\)\.  Stop\./\1/p'))$(if $(S_ERR),$(error $(S_ERR))))

.PHONY: sweep fss systematics study-runs
# One scale through its summary (S_RUN: the scales, from the targets below).
S_RUN ?=
.PHONY: $(S_RUN:%=study-run-%)
study-runs: $(S_RUN:%=study-run-%)
$(S_RUN:%=study-run-%): study-run-%:
	+$(STUDY_MAKE) SCALE=$* summary
# In the collecting make, each summary is made by its own scale's make: a no-op once
# the runs above have made it, the plan of that scale under make -n.
s_summary_rules = $(foreach s,$1,$(eval $(call s_summary,$s): ; +$$(STUDY_MAKE) S_COLLECT= SCALE=$s summary))
# study_steps SCALES,EXTRA_GOALS_OF_THE_BASE: cost, samples, the base's pass 1 (the
# variants that change only the analysis share it: run once, before they start side by
# side), runs, then the base's extras.
define study_steps
	+@for s in $1; do $(S_ASK) SCALE=$$s pipe-cost; done | \
	    awk '{ print } { sub(/.*estimated /, ""); t += $$1 } END { printf "total: estimated %.0f CPU min\n", t }'
	+$(STUDY_MAKE) SCALE=$(STUDY_BASE) pipe-samples
	+$(STUDY_MAKE) SCALE=$(STUDY_BASE) pipe-curves
	+$(STUDY_MAKE) study-runs S_RUN='$1'
	$(if $2,+$(STUDY_MAKE) SCALE=$(STUDY_BASE) $2)
endef

# --- make sweep PARAM=... VALUES="..." ------------------------------------------
ifneq ($(filter sweep,$(MAKECMDGOALS)),)
$(if $(PARAM),,$(error make sweep: set PARAM (one of: $(P_VARIANT_PARAMS))))
$(if $(filter $(PARAM),$(P_VARIANT_PARAMS)),,$(error make sweep: PARAM must be one of: $(P_VARIANT_PARAMS) (got '$(PARAM)')))
$(if $(VALUES),,$(error make sweep: set VALUES="v1 v2 ..." (the settings of $(PARAM))))
S_BASE_VALUE_$(PARAM) := $(call s_base_value,$(PARAM))
S_SWEEP_SCALES := $(foreach v,$(VALUES),$(call s_scale,$(PARAM),$v))
$(call s_check,$(S_SWEEP_SCALES))
S_SWEEP_DIR := $(FIG_ROOT)/sweep-$(PARAM)
sweep:
	$(call study_steps,$(S_SWEEP_SCALES))
	+$(STUDY_MAKE) $(S_SWEEP_DIR)/sweep.png PARAM=$(PARAM) VALUES='$(VALUES)' S_COLLECT=sweep
endif
ifeq ($(S_COLLECT),sweep)
S_BASE_VALUE_$(PARAM) := $(call s_base_value,$(PARAM))
S_SWEEP_SCALES := $(foreach v,$(VALUES),$(call s_scale,$(PARAM),$v))
S_SWEEP_DIR := $(FIG_ROOT)/sweep-$(PARAM)
$(call s_summary_rules,$(S_SWEEP_SCALES))
$(S_SWEEP_DIR)/summary.txt: $(foreach s,$(S_SWEEP_SCALES),$(call s_summary,$s)) pipelines/study.sh
	bash pipelines/study.sh collect $@ '$(VALUES)' $(foreach s,$(S_SWEEP_SCALES),$(call s_summary,$s))
$(S_SWEEP_DIR)/sweep.png $(S_SWEEP_DIR)/sweep.pdf &: $(S_SWEEP_DIR)/summary.txt pipelines/sweep.gp pipelines/common.gp
	bash pipelines/study.sh plot sweep $(S_SWEEP_DIR) $(PARAM) $(OUT_ROOT) \
	    '$(PARAM) sweep on the $(STUDY_BASE) scale (one ensemble per setting)'
endif

# --- make fss -----------------------------------------------------------------------
S_BASE_VALUE_n = $(call s_base_value,n)
S_FSS_SCALES = $(foreach v,$(FSS_SIZES),$(call s_scale,n,$v))
ifneq ($(filter fss,$(MAKECMDGOALS)),)
S_BASE_VALUE_n := $(call s_base_value,n)
$(call s_check,$(S_FSS_SCALES))
fss:
	$(call study_steps,$(S_FSS_SCALES))
	+$(STUDY_MAKE) $(FIG_ROOT)/fss/fss.png S_COLLECT=fss FSS_SIZES='$(FSS_SIZES)'
endif
ifeq ($(S_COLLECT),fss)
S_BASE_VALUE_n := $(call s_base_value,n)
$(call s_summary_rules,$(S_FSS_SCALES))
# Each size's cell edge in D_max (from its samples' metadata) joins its summary.
$(FIG_ROOT)/fss/summary.txt: $(foreach s,$(S_FSS_SCALES),$(call s_summary,$s)) pipelines/study.sh
	bash pipelines/study.sh collect $@ '$(FSS_SIZES)' $(foreach s,$(S_FSS_SCALES),$(call s_summary,$s))
	bash pipelines/study.sh cells $@ $(OUT_ROOT) $(S_FSS_SCALES)
$(FIG_ROOT)/fss/fss.png $(FIG_ROOT)/fss/fss.pdf &: $(FIG_ROOT)/fss/summary.txt pipelines/fss.gp pipelines/common.gp
	bash pipelines/study.sh plot fss $(FIG_ROOT)/fss n $(OUT_ROOT) \
	    'finite-size study on the $(STUDY_BASE) scale: one ensemble per size, $(FSS_SIZES) grains'
endif

# --- make systematics --------------------------------------------------------------
ifneq ($(filter systematics,$(MAKECMDGOALS)),)
S_SYS_SCALES := $(STUDY_BASE) $(SYS_VARIANTS:%=$(STUDY_BASE)_%)
$(call s_check,$(S_SYS_SCALES))
systematics:
	$(call study_steps,$(S_SYS_SCALES),pipe-fits)
	+$(STUDY_MAKE) $(SYS_TABLE) $(FIG_ROOT)/systematics/systematics.png S_COLLECT=systematics \
	    SYS_VARIANTS='$(SYS_VARIANTS)'
endif
ifeq ($(S_COLLECT),systematics)
S_SYS_SCALES := $(STUDY_BASE) $(SYS_VARIANTS:%=$(STUDY_BASE)_%)
S_SYS_NAMES := baseline $(SYS_VARIANTS) $(P_FITS:%=fit_%)
S_SYS_SUMMARIES := $(foreach s,$(S_SYS_SCALES),$(call s_summary,$s)) $(P_FITS:%=$(OUT_ROOT)/$(STUDY_BASE)/fits/%/summary.txt)
$(call s_summary_rules,$(S_SYS_SCALES))
$(P_FITS:%=$(OUT_ROOT)/$(STUDY_BASE)/fits/%/summary.txt): ; +$(STUDY_MAKE) S_COLLECT= SCALE=$(STUDY_BASE) pipe-fits
$(FIG_ROOT)/systematics/summary.txt: $(S_SYS_SUMMARIES) pipelines/study.sh
	bash pipelines/study.sh collect $@ '$(S_SYS_NAMES)' $(S_SYS_SUMMARIES)
$(SYS_TABLE): $(FIG_ROOT)/systematics/summary.txt pipelines/study.sh
	bash pipelines/study.sh wide $< $@ '$(STUDY_BASE)'
$(FIG_ROOT)/systematics/systematics.png $(FIG_ROOT)/systematics/systematics.pdf &: $(FIG_ROOT)/systematics/summary.txt \
    pipelines/systematics.gp pipelines/common.gp
	bash pipelines/study.sh plot systematics $(FIG_ROOT)/systematics variant $(OUT_ROOT) \
	    'systematics on the $(STUDY_BASE) scale: one choice changed per point (baseline first)'
endif
