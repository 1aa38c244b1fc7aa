# Studies over studies: each setting is a variant study, a small file that includes the
# base study and overrides its keys (written by make to $(OUT_ROOT)/studies/NAME.mk,
# NAME = BASE_PARAM_VALUE), run through its summary; then the summaries are compared.
#
#   make sweep PARAM=inertial VALUES="2e-5 5e-5 2e-4 1e-3"   $(FIG_ROOT)/sweep-inertial/
#   make fss                       FSS_SIZES="2500 10000 40000": $(FIG_ROOT)/fss/
#   make systematics               SYS_VARIANTS (PARAM_VALUE each), the fit choices:
#                                  bench/results/systematics.txt, $(FIG_ROOT)/systematics/
#
# STUDY_BASE (default sys: the paper's physics on 16 samples of 10 000 grains; a name in
# studies/ or a path to a study file) is the base, and this make reads it as its study; a
# setting equal to the base's own value is the base itself. A variant shares what its
# change leaves alone: the base's prepared samples unless it changes the preparation,
# and the base's pass-1 runs unless it changes the loading (so sys_window_1e-4 costs its
# windows only). Its output is $(OUT_ROOT)/NAME, its figures $(OUT_ROOT)/NAME/figures.
#
#   PARAM       VALUE                         key(s) set             shares
#   inertial    inertial number               P_I                    samples
#   mu          friction coefficient          P_MU                   samples
#   kn-level    k_n / sigma3                  P_KN_LEVEL             nothing
#   d-max       size ratio D_max / D_min      P_D_MAX                nothing
#   damping     per-pair or rate              P_DAMPING              samples
#   integrator  NAME-C (gear-0.1, verlet-0.3) P_INTEGRATOR, P_DT     samples
#   window      the small window W            P_SMALL_W              samples, runs
#   rattlers    keep, drop-triangles, drop-grains  P_RATTLERS        samples, runs
#   nsamp       ensemble size                 P_NSAMP                samples, runs
#   n           grains per sample; the ensemble keeps the base's total grain
#               count (at least P_BOOT_MIN samples)  P_N, P_NSAMP    nothing
#
# Each target first prints the estimated CPU time of every setting (make pipe-cost),
# prepares the base's samples and runs its pass 1, runs the settings (make -j runs them
# side by side; LAUNCH wraps every expensive job as in a single study), then collects.
# Everything is a file: a second run does nothing, a new value runs only that value;
# make -n shows the plan of every setting (it writes the variant files, nothing else).
FSS_SIZES ?= 2500 10000 40000
SYS_VARIANTS ?= rattlers_drop-triangles rattlers_drop-grains window_2e-5 window_1e-4 \
    inertial_2e-5 inertial_2e-4 damping_rate
SYS_TABLE ?= bench/results/systematics.txt
S_PARAMS := inertial mu kn-level d-max damping integrator window rattlers nsamp n
S_DIR := $(OUT_ROOT)/studies

ifneq ($(filter $(P_STUDY_GOALS),$(MAKECMDGOALS)),)
# The base's own value of each parameter (an empty key: the tool's default).
S_BASE_inertial := $(P_I)
S_BASE_mu := $(or $(P_MU),1)
S_BASE_kn-level := $(or $(P_KN_LEVEL),1000)
S_BASE_d-max := $(or $(P_D_MAX),3)
S_BASE_damping := $(or $(P_DAMPING),per-pair)
S_BASE_integrator := $(or $(P_INTEGRATOR),gear)-$(or $(P_DT),$(if $(filter verlet,$(P_INTEGRATOR)),0.3,0.1))
S_BASE_window := $(P_SMALL_W)
S_BASE_rattlers := $(P_RATTLERS)
S_BASE_nsamp := $(P_NSAMP)
S_BASE_n := $(P_N)

# A value checked when make reads this (s_check PARAM,VALUE): the message names it.
s_num = $(shell awk -v v='$1' -v k='$2' 'BEGIN { ok = v ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$$/ && v + 0 > 0; \
    if (k == "int") ok = ok && v ~ /^[0-9]+$$/; print ok ? "ok" : "bad" }')
s_fail = $(error make $(filter $(P_STUDY_GOALS),$(MAKECMDGOALS)): $1 must be $3 (got '$2'))
s_check_num = $(if $(filter ok,$(call s_num,$2,$3)),,$(call s_fail,$1,$2,$4))
s_check = $(if $(filter $1,$(S_PARAMS)),,$(error make $(filter $(P_STUDY_GOALS),$(MAKECMDGOALS)): unknown parameter '$1' (one of: $(S_PARAMS))))$(strip \
    $(if $(filter inertial mu kn-level window,$1),$(call s_check_num,$1,$2,,a positive number)) \
    $(if $(filter d-max,$1),$(call s_check_num,$1,$2,,a number above 1)) \
    $(if $(filter nsamp n,$1),$(call s_check_num,$1,$2,int,a whole number)) \
    $(if $(filter damping,$1),$(if $(filter per-pair rate,$2),,$(call s_fail,$1,$2,per-pair or rate))) \
    $(if $(filter rattlers,$1),$(if $(filter keep drop-triangles drop-grains,$2),,$(call s_fail,$1,$2,keep$(,) drop-triangles or drop-grains))) \
    $(if $(filter integrator,$1),$(if $(and $(filter gear verlet,$(firstword $(subst -, ,$2))),$(word 2,$(subst -, ,$2))),,$(call s_fail,$1,$2,NAME-C with NAME gear or verlet))))
, := ,

# s_name PARAM,VALUE: the study of one setting (the base itself for the base's value).
s_name = $(if $(filter $2,$(S_BASE_$1)),$(P_NAME),$(P_NAME)_$1_$2)
s_file = $(S_DIR)/$1.mk
s_summary = $(if $(filter $(P_NAME),$1),$(P_F)/summary.txt,$(OUT_ROOT)/$1/figures/summary.txt)
# The keys a setting overrides, one 'KEY := value' a word (| for the space), and what it
# shares: the base's samples and pass-1 runs, or its own (an empty folder key: a base that
# shares another study's folders must not pass them to a setting that changes the physics).
s_nsamp_n = $(shell awk 'BEGIN { k = int($(P_N) * $(P_NSAMP) / $1 + 0.5); m = $(P_BOOT_MIN); print k < m ? m : k }')
s_keys = $(strip \
    $(if $(filter inertial,$1),P_I|:=|$2) $(if $(filter mu,$1),P_MU|:=|$2) \
    $(if $(filter kn-level,$1),P_KN_LEVEL|:=|$2) $(if $(filter d-max,$1),P_D_MAX|:=|$2) \
    $(if $(filter damping,$1),P_DAMPING|:=|$2) \
    $(if $(filter integrator,$1),P_INTEGRATOR|:=|$(firstword $(subst -, ,$2)) P_DT|:=|$(word 2,$(subst -, ,$2))) \
    $(if $(filter window,$1),P_SMALL_W|:=|$2) $(if $(filter rattlers,$1),P_RATTLERS|:=|$2) \
    $(if $(filter nsamp,$1),P_NSAMP|:=|$2) $(if $(filter n,$1),P_N|:=|$2 P_NSAMP|:=|$(call s_nsamp_n,$2)) \
    $(if $(filter-out kn-level d-max n,$1),P_SAMPLE_DIR|:=|$(P_SAMPLE_KEY),P_SAMPLE_DIR|:=|) \
    $(if $(filter window rattlers nsamp,$1),P_RUN_DIR|:=|$(P_RUN_KEY),P_RUN_DIR|:=|) P_FIG_UNDER|:=|out)

# One setting: its study file (rewritten only when its text changes; written under -n
# too, so that make -n shows the setting's plan), and its summary, made by the setting's
# own make (always asked: a no-op when it is up to date) once the base's pass 1 is done.
S_FIRST := $(P_SAMPLES:%=$(P_SAMPLE_DIR)/%.gran) $(P_CURVES)
define s_setting
$(call s_file,$1): pipe-force
	+@mkdir -p $$(@D)
	+@printf '%s\n' '# make $(filter $(P_STUDY_GOALS),$(MAKECMDGOALS)): the study $(STUDY) with $2 = $3 (pipelines/studies.mk)' \
	    'include $(STUDY)' $(foreach k,$(call s_keys,$2,$3),'$(subst |, ,$k)') > $$@.tmp
	+@cmp -s $$@.tmp $$@ && rm -f $$@.tmp || mv -f $$@.tmp $$@
$(call s_summary,$1): $(call s_file,$1) pipe-force | study-cost $(S_FIRST)
	+$$(MAKE) --no-print-directory STUDY=$(call s_file,$1) summary
endef
# s_settings PARAM,VALUES: checks every value, defines each setting once.
s_settings = $(foreach v,$2,$(call s_check,$1,$v))$(foreach v,$2,$(if $(filter $(P_NAME),$(call s_name,$1,$v)),,$(if \
    $(S_DEFINED_$(call s_name,$1,$v)),,$(eval S_DEFINED_$(call s_name,$1,$v) := 1)$(eval $(call s_setting,$(call s_name,$1,$v),$1,$v)))))
# Before the base's own pass 1 (which its stage makefile starts, before make restarts).
$(P_STAGES_MK): | study-cost
endif

.PHONY: sweep fss systematics
# --- make sweep PARAM=... VALUES="..." ------------------------------------------
ifneq ($(filter sweep,$(MAKECMDGOALS)),)
$(if $(PARAM),,$(error make sweep: set PARAM (one of: $(S_PARAMS))))
$(if $(filter $(PARAM),$(S_PARAMS)),,$(error make sweep: PARAM must be one of: $(S_PARAMS) (got '$(PARAM)')))
$(if $(VALUES),,$(error make sweep: set VALUES="v1 v2 ..." (the settings of $(PARAM))))
$(call s_settings,$(PARAM),$(VALUES))
S_SWEEP := $(foreach v,$(VALUES),$(call s_name,$(PARAM),$v))
S_RUN += $(S_SWEEP)
S_SWEEP_DIR := $(FIG_ROOT)/sweep-$(PARAM)
sweep: $(S_SWEEP_DIR)/sweep.png $(S_SWEEP_DIR)/sweep.pdf
# A summary collected for other settings than VALUES is collected again.
S_SWEEP_NOW := $(if $(wildcard $(S_SWEEP_DIR)/summary.txt),$(shell awk '!/^\#/ && NF && !s[$$1]++ { print $$1 }' $(S_SWEEP_DIR)/summary.txt))
ifneq ($(strip $(S_SWEEP_NOW)),$(strip $(VALUES)))
$(S_SWEEP_DIR)/summary.txt: pipe-force
endif
$(S_SWEEP_DIR)/summary.txt: $(foreach s,$(S_SWEEP),$(call s_summary,$s)) pipelines/study.sh
	bash pipelines/study.sh collect $@ '$(VALUES)' $(foreach s,$(S_SWEEP),$(call s_summary,$s))
$(S_SWEEP_DIR)/sweep.png $(S_SWEEP_DIR)/sweep.pdf &: $(S_SWEEP_DIR)/summary.txt pipelines/sweep.gp pipelines/common.gp
	bash pipelines/study.sh plot sweep $(S_SWEEP_DIR) $(PARAM) $(OUT_ROOT) \
	    '$(PARAM) sweep on the $(P_NAME) scale (one ensemble per setting)'
endif

# --- make fss -----------------------------------------------------------------------
ifneq ($(filter fss,$(MAKECMDGOALS)),)
$(call s_settings,n,$(FSS_SIZES))
S_FSS := $(foreach v,$(FSS_SIZES),$(call s_name,n,$v))
S_RUN += $(S_FSS)
fss: $(FIG_ROOT)/fss/fss.png $(FIG_ROOT)/fss/fss.pdf
S_FSS_NOW := $(if $(wildcard $(FIG_ROOT)/fss/summary.txt),$(shell awk '!/^\#/ && NF && !s[$$1]++ { print $$1 }' $(FIG_ROOT)/fss/summary.txt))
ifneq ($(strip $(S_FSS_NOW)),$(strip $(FSS_SIZES)))
$(FIG_ROOT)/fss/summary.txt: pipe-force
endif
# Each size's cell edge in D_max (from its samples' metadata) joins its summary.
$(FIG_ROOT)/fss/summary.txt: $(foreach s,$(S_FSS),$(call s_summary,$s)) pipelines/study.sh
	bash pipelines/study.sh collect $@ '$(FSS_SIZES)' $(foreach s,$(S_FSS),$(call s_summary,$s))
	bash pipelines/study.sh cells $@ $(OUT_ROOT) $(P_SAMPLE_DIR) $(S_FSS)
$(FIG_ROOT)/fss/fss.png $(FIG_ROOT)/fss/fss.pdf &: $(FIG_ROOT)/fss/summary.txt pipelines/fss.gp pipelines/common.gp
	bash pipelines/study.sh plot fss $(FIG_ROOT)/fss n $(OUT_ROOT) \
	    'finite-size study on the $(P_NAME) scale: one ensemble per size, $(FSS_SIZES) grains'
endif

# --- make systematics --------------------------------------------------------------
ifneq ($(filter systematics,$(MAKECMDGOALS)),)
s_vparam = $(firstword $(subst _, ,$1))
s_vvalue = $(patsubst $(call s_vparam,$1)_%,%,$1)
$(foreach v,$(SYS_VARIANTS),$(call s_settings,$(call s_vparam,$v),$(call s_vvalue,$v)))
S_SYS := $(P_NAME) $(foreach v,$(SYS_VARIANTS),$(call s_name,$(call s_vparam,$v),$(call s_vvalue,$v)))
S_RUN += $(S_SYS)
S_SYS_NAMES := baseline $(SYS_VARIANTS) $(P_FITS:%=fit_%)
S_SYS_SUMMARIES := $(foreach s,$(S_SYS),$(call s_summary,$s)) $(P_FITS:%=$(P_O)/fits/%/summary.txt)
systematics: $(SYS_TABLE) $(FIG_ROOT)/systematics/systematics.png $(FIG_ROOT)/systematics/systematics.pdf
$(FIG_ROOT)/systematics/summary.txt: $(S_SYS_SUMMARIES) pipelines/study.sh
	bash pipelines/study.sh collect $@ '$(S_SYS_NAMES)' $(S_SYS_SUMMARIES)
$(SYS_TABLE): $(FIG_ROOT)/systematics/summary.txt pipelines/study.sh
	bash pipelines/study.sh wide $< $@ '$(P_NAME)'
$(FIG_ROOT)/systematics/systematics.png $(FIG_ROOT)/systematics/systematics.pdf &: $(FIG_ROOT)/systematics/summary.txt \
    pipelines/systematics.gp pipelines/common.gp
	bash pipelines/study.sh plot systematics $(FIG_ROOT)/systematics variant $(OUT_ROOT) \
	    'systematics on the $(P_NAME) scale: one choice changed per point (baseline first)'
endif

# The estimated CPU time of every setting, before anything runs (after the settings above).
ifneq ($(filter $(P_STUDY_GOALS),$(MAKECMDGOALS)),)
S_SETTINGS = $(sort $(foreach s,$(S_RUN),$(if $(filter $(P_NAME),$s),,$s)))
.PHONY: study-cost
study-cost: $(foreach s,$(S_SETTINGS),$(call s_file,$s))
	+@$(if $(MAKE_RESTARTS),exit 0;) for f in $(STUDY) $(foreach s,$(S_SETTINGS),$(call s_file,$s)); do \
	    $(MAKE) -s --no-print-directory STUDY=$$f pipe-cost || exit 1; done | \
	    awk '{ print } { sub(/.*estimated /, ""); t += $$1 } END { printf "total: estimated %.0f CPU min\n", t }'
endif
