# Variant scales: SCALE=BASE_PARAM_VALUE is the scale BASE with one choice changed
# (pipelines/variants.inc: included by figures.mk after the base's parameters, before their defaults).
# A variant shares what the choice leaves unchanged: the base's prepared samples
# unless the choice changes the preparation, and the base's pass-1 runs unless it
# changes the loading (so sys_window_1e-4 costs its windows only). Its own output
# is $(OUT_ROOT)/SCALE, its figures $(OUT_ROOT)/SCALE/figures.
#
#   PARAM       VALUE                         changes               shares
#   inertial    inertial number               --inertial            samples
#   mu          friction coefficient          --mu                  samples
#   kn-level    k_n / sigma3                  --kn-level (both)     nothing
#   d-max       size ratio D_max / D_min      gran-prepare --d-max  nothing
#   damping     per-pair or rate              --damping-mode        samples
#   integrator  NAME-C (gear-0.1, verlet-0.3) --integrator, --dt-factor  samples
#   window      the small window W            P_SMALL_W             samples, runs
#   rattlers    keep, drop-triangles, drop-grains  P_RATTLERS       samples, runs
#   nsamp       ensemble size                 P_NSAMP               samples, runs
#   n           grains per sample; the ensemble keeps the base's total grain
#               count (at least P_BOOT_MIN samples)  P_N, P_NSAMP   nothing
P_VARIANT_PARAMS := inertial mu kn-level d-max damping integrator window rattlers nsamp n
ifneq ($(P_VPARAM),)
ifneq ($(words $(P_SCALE_WORDS)),3)
$(error SCALE=$(SCALE): a variant is BASE_PARAM_VALUE, one choice at a time)
endif
ifeq ($(filter $(P_VPARAM),$(P_VARIANT_PARAMS)),)
$(error SCALE=$(SCALE): unknown parameter '$(P_VPARAM)' (one of: $(P_VARIANT_PARAMS)))
endif
# p_number KIND: the value checked as a positive number (KIND int: a whole one >= 1).
p_vcheck = $(shell awk -v v='$(P_VVALUE)' -v k='$1' 'BEGIN { ok = v ~ /^[0-9]*\.?[0-9]+([eE][-+]?[0-9]+)?$$/ && v + 0 > 0; \
    if (k == "int") ok = ok && v ~ /^[0-9]+$$/; print ok ? "ok" : "bad" }')
p_vfail = $(error SCALE=$(SCALE): $(P_VPARAM) must be $1 (got '$(P_VVALUE)'))
P_VBASE_O := $(OUT_ROOT)/$(P_BASE)
P_SAMPLE_DIR := $(if $(P_SAMPLE_DIR),$(P_SAMPLE_DIR),$(P_VBASE_O)/samples)
ifeq ($(P_VPARAM),inertial)
$(if $(filter ok,$(call p_vcheck)),,$(call p_vfail,a positive number))
P_I := $(P_VVALUE)
else ifeq ($(P_VPARAM),mu)
$(if $(filter ok,$(call p_vcheck)),,$(call p_vfail,a positive number))
P_DEM_EXTRA += --mu $(P_VVALUE)
else ifeq ($(P_VPARAM),kn-level)
$(if $(filter ok,$(call p_vcheck)),,$(call p_vfail,a positive number))
P_DEM_EXTRA += --kn-level $(P_VVALUE)
P_PREP_EXTRA += --kn-level $(P_VVALUE)
P_SAMPLE_DIR := $(PIPE_OUT)/samples
else ifeq ($(P_VPARAM),d-max)
$(if $(filter ok,$(call p_vcheck)),,$(call p_vfail,a number above 1))
P_PREP_EXTRA += --d-max $(P_VVALUE)
P_SAMPLE_DIR := $(PIPE_OUT)/samples
else ifeq ($(P_VPARAM),damping)
$(if $(filter per-pair rate,$(P_VVALUE)),,$(call p_vfail,per-pair or rate))
P_DEM_EXTRA += --damping-mode $(P_VVALUE)
else ifeq ($(P_VPARAM),integrator)
P_INTEGRATOR := $(word 1,$(subst -, ,$(P_VVALUE)))
P_DT := $(word 2,$(subst -, ,$(P_VVALUE)))
$(if $(and $(filter gear verlet,$(P_INTEGRATOR)),$(P_DT)),,$(call p_vfail,NAME-C with NAME gear or verlet))
else ifeq ($(P_VPARAM),window)
$(if $(filter ok,$(call p_vcheck)),,$(call p_vfail,a positive number))
P_SMALL_W := $(P_VVALUE)
P_RUN := $(P_VBASE_O)/run
else ifeq ($(P_VPARAM),rattlers)
P_RATTLERS := $(P_VVALUE)
P_RUN := $(P_VBASE_O)/run
else ifeq ($(P_VPARAM),nsamp)
$(if $(filter ok,$(call p_vcheck,int)),,$(call p_vfail,a whole number))
P_NSAMP := $(P_VVALUE)
P_RUN := $(P_VBASE_O)/run
else ifeq ($(P_VPARAM),n)
$(if $(filter ok,$(call p_vcheck,int)),,$(call p_vfail,a whole number))
P_NSAMP := $(shell awk 'BEGIN { k = int($(P_N) * $(P_NSAMP) / $(P_VVALUE) + 0.5); m = $(or $(P_BOOT_MIN),5); print k < m ? m : k }')
P_N := $(P_VVALUE)
P_SAMPLE_DIR := $(PIPE_OUT)/samples
endif
endif
