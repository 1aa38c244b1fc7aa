# Figure pipelines (DESIGN section 8): make fig1 ... fig7, fig-null, figures.
# Make does the scheduling: every sample, curve and strain window is its own
# target, so `make -j` runs the ensemble in parallel and a second run does nothing.
#
#   make figures                        the quick study (studies/quick.mk; SCALE=quick)
#   make -j2 figures SCALE=paper        studies/paper.mk: 50 x 10 000 grains + one of 45 000
#   make figures STUDY=path/mine.mk     a study of one's own: $(OUT_ROOT)/mine, $(FIG_ROOT)/mine
#   make figures LAUNCH='srun -n1 -c1'  wrap every expensive job in a launcher
#
# A study is a data file (studies/*.mk): KEY := value lines, every physical and
# analysis choice by name (studies/paper.mk documents each key), a variant a file
# that includes its base and overrides keys. These rules read only those keys.
#
# Pass 1: each sample is prepared and loaded to P_EPS, writing its curve and
# keeping checkpoints. The ensemble's mean curve gives eps_cv and eps_peak, and
# the stages are placed relative to them; the shear collapse fits eps_cs, a stage
# too. Stages are values make computes while it runs: they are written to a small
# makefile ($(P_O)/stages.mk, stages-cs.mk) that make remakes and then re-reads by
# itself (GNU make restarts after remaking an included makefile), so one `make`
# converges: the stages a make moves are recomputed by the same make. Pass 2: each
# window resumes from the latest checkpoint below its stage (exact resume) and keeps
# only the triangle table of the pair's displacement gradients; the rest is cheap
# table work.

SCALE ?= quick
LAUNCH ?=
# OUT_ROOT, FIG_ROOT: where every study's output and shipped figures go (the tests
# move them to a temporary folder; PIPE_OUT and PIPE_FIG name one study's alone).
OUT_ROOT ?= out
FIG_ROOT ?= figures
# make sweep, fss and systematics read their base study (pipelines/studies.mk).
STUDY_BASE ?= sys
P_STUDY_GOALS := sweep fss systematics
ifneq ($(filter $(P_STUDY_GOALS),$(MAKECMDGOALS)),)
STUDY := $(if $(filter %.mk,$(STUDY_BASE)),$(STUDY_BASE),studies/$(STUDY_BASE).mk)
endif
STUDY ?= studies/$(SCALE).mk
P_NAME := $(basename $(notdir $(STUDY)))

# A path with white space would be split by the recipes (and `rm -rf` would remove the
# part before the space): refused when the makefile is read, naming the variable.
P_PATH_VARS := OUT_ROOT FIG_ROOT PIPE_OUT PIPE_FIG STUDY BIN STUDY_BASE SYS_TABLE
$(foreach v,$(P_PATH_VARS),$(if $(word 2,$($v)),\
    $(error $v='$($v)': white space in a path is not supported (use a path without blanks))))

# The keys of a study (studies/paper.mk says what each one is). Every key must be set
# (an empty value: the tool's default), and a P_ name that is not a key is refused.
P_KEYS := P_NSAMP P_N P_SEED0 P_BIG_N P_BIG_SEED P_PREP_METHOD P_D_MAX P_KN_LEVEL \
    P_I P_MU P_DAMPING P_INTEGRATOR P_DT P_EPS P_CURVE_EVERY P_CKPT_EVERY P_KEEP_UNTIL P_KEEP_EVERY \
    P_THREADS P_SMOOTH P_DIV_DELTAS P_SHEAR_DELTAS P_SMALL_W P_BIG_W P_FIG7_WINDOWS P_FIG3_EPS P_FIG3_W \
    P_MAP_LEVEL P_BIG_MAP_LEVEL P_RATTLERS P_RATTLER_MIN P_NSHUFFLES P_SHUFFLE_SEED P_BOOT P_BOOT_MIN \
    P_SAMPLE_DIR P_RUN_DIR P_FIG_UNDER P_BAND_MIN_W P_BAND_DELTAS P_BAND_CELL P_ONSET_FRACTION P_SUCCESSIVE P_METHOD_DELTA
P_VARS_BEFORE := $(filter P_%,$(.VARIABLES))
ifeq ($(wildcard $(STUDY)),)
ifneq ($(filter fig% figures summary pipe-% sweep fss systematics acc-samples,$(MAKECMDGOALS)),)
$(error STUDY=$(STUDY): no such study file (the shipped ones: $(notdir $(wildcard studies/*.mk))))
endif
else
include $(STUDY)
P_UNKNOWN_KEYS := $(filter-out $(P_KEYS) $(P_VARS_BEFORE) P_VARS_BEFORE,$(filter P_%,$(.VARIABLES)))
$(if $(P_UNKNOWN_KEYS),$(error $(STUDY): unknown key(s) $(P_UNKNOWN_KEYS) (the keys: studies/paper.mk)))
P_MISSING_KEYS := $(strip $(foreach k,$(P_KEYS),$(if $(filter undefined,$(origin $k)),$k)))
$(if $(P_MISSING_KEYS),$(error $(STUDY): key(s) not set: $(P_MISSING_KEYS) (an empty value is the tool's default)))
# A value is the words after ':=' (a comment's leading blanks are not part of it).
$(foreach k,$(P_KEYS),$(eval $k := $(strip $($k))))
endif
ifneq ($(filter-out keep drop-triangles drop-grains,$(P_RATTLERS)),)
$(error $(STUDY): P_RATTLERS must be keep, drop-triangles or drop-grains (got '$(P_RATTLERS)'))
endif
ifneq ($(filter-out figures out,$(P_FIG_UNDER)),)
$(error $(STUDY): P_FIG_UNDER must be figures or out (got '$(P_FIG_UNDER)'))
endif
ifeq ($(P_NSAMP),1)
ifneq ($(filter fig5 fig6 fig7 figures summary,$(MAKECMDGOALS)),)
$(error $(STUDY) has a single sample: the collapse fits behind fig5, fig6, fig7 need an ensemble; make pipe-windows fig1 fig2 fig3 fig4 fig-null)
endif
endif

PIPE_OUT ?= $(OUT_ROOT)/$(P_NAME)
PIPE_FIG ?= $(if $(filter out,$(P_FIG_UNDER)),$(OUT_ROOT)/$(P_NAME)/figures,$(FIG_ROOT)/$(P_NAME))
P_O := $(PIPE_OUT)
P_F := $(PIPE_FIG)
# The samples and pass-1 runs: the study's own, or those of another study it shares
# (P_SAMPLE_DIR, P_RUN_DIR: folders under OUT_ROOT; the variants of make sweep share their base's).
P_SAMPLE_KEY := $(or $(P_SAMPLE_DIR),$(P_NAME)/samples)
P_RUN_KEY := $(or $(P_RUN_DIR),$(P_NAME)/run)
P_SAMPLE_DIR := $(if $(P_SAMPLE_DIR),$(OUT_ROOT)/$(P_SAMPLE_DIR),$(P_O)/samples)
P_RUN := $(if $(P_RUN_DIR),$(OUT_ROOT)/$(P_RUN_DIR),$(P_O)/run)
P_FIG3_SAMPLE := data_samples/pipe/fig3-2500.gran
P_SAMPLES := $(shell seq -f 's%02g' 1 $(P_NSAMP))
P_MAP_SAMPLE := s01
P_BIG := $(if $(P_BIG_N),big,s01)
P_FIG7_SAMPLES := $(if $(P_BIG_N),big,$(P_SAMPLES))
# The options of the tools, from the keys (an empty key: the tool's default).
P_PREP_OPTS := $(strip $(if $(P_PREP_METHOD),--method $(P_PREP_METHOD)) $(if $(P_D_MAX),--d-max $(P_D_MAX)) \
    $(if $(P_KN_LEVEL),--kn-level $(P_KN_LEVEL)))
P_DEM := $(strip --inertial $(P_I) $(if $(P_INTEGRATOR),--integrator $(P_INTEGRATOR)) $(if $(P_DT),--dt-factor $(P_DT)) \
    $(if $(P_MU),--mu $(P_MU)) $(if $(P_KN_LEVEL),--kn-level $(P_KN_LEVEL)) $(if $(P_DAMPING),--damping-mode $(P_DAMPING)))

# -n, -q and -t: make only looks (remakes no makefile while reading, see the stages).
P_DRY := $(strip $(foreach f,n q t,$(findstring $f,$(firstword -$(MAKEFLAGS)))))

# Tools: order-only prerequisites, so relinking a tool does not re-run an ensemble.
P_T = $(foreach t,$1,$(BIN)/gran-$t)

# The top Makefile's .SECONDARY: means a deleted intermediate file alone would not
# be noticed; a rule whose prerequisite is missing gets this phony one as well.
.PHONY: pipe-force
pipe-force: ;
p_deps = $1 $(if $(filter-out $(wildcard $1),$1),pipe-force)
P_IN = $(filter-out pipe-force,$^)

# Stage files and windows. A window is STAGE-wW; its fields follow the stage's branch.
P_DIV_STAGES := $(addprefix d,$(P_DIV_DELTAS))
P_SHEAR_STAGES := $(addprefix s,$(P_SHEAR_DELTAS))
P_FIG2_STAGES := p0 p1 p2
# The band crossover's stages besides eps_cs: eps1 = eps_peak (1 - D) (0.65 eps_peak, where
# the method looks, at D = 0.35).
P_BAND_STAGES := $(addprefix b,$(P_BAND_DELTAS))
P_STAGES := cv peak $(P_DIV_STAGES) $(P_SHEAR_STAGES) $(P_FIG2_STAGES) $(P_BAND_STAGES)
P_STAGE_FILES := $(addprefix $(P_O)/stages/,$(P_STAGES))
p_fields = $(if $(filter d% cv,$1),div,shear)
P_DIV_WINS := $(addsuffix -w$(P_SMALL_W),$(P_DIV_STAGES))
# Divergence stages at D <= 0 (eps_cv itself, the critical stage) have no L Delta^nu:
# every divergence collapse leaves them out by name (--exclude-eps, their eps1 read when
# the recipe runs). $(call p_nofit,ESC): ESC is $$ in a rule, $$$$ in a define.
P_DIV_NOFIT := $(strip $(foreach d,$(P_DIV_DELTAS),$(if $(shell awk 'BEGIN { exit !($d <= 0) }' && echo y),d$d)))
p_nofit = $(if $(P_DIV_NOFIT),--exclude-eps $1(cat $(P_DIV_NOFIT:%=$(P_O)/stages/%) | paste -sd, -))
P_SHEAR_WINS := $(addsuffix -w$(P_SMALL_W),$(P_SHEAR_STAGES))
P_FIG7_WINS := $(addprefix cs-w,$(P_FIG7_WINDOWS))
P_FIG2_WINS := $(addsuffix -w$(P_BIG_W),$(P_FIG2_STAGES))
# The band crossover (pipelines/observables.mk): the windows of P_FIG7_WINDOWS from
# P_BAND_MIN_W on, at eps_cs and at the P_BAND_STAGES, on every sample of the ensemble
# (not fig7's large sample alone: a single sample has no error to weight the crossover
# fit with). An empty P_BAND_MIN_W, or a single sample: no band crossover.
P_BAND_WINDOWS := $(strip $(if $(and $(P_BAND_MIN_W),$(filter-out 1,$(P_NSAMP))),$(foreach w,$(P_FIG7_WINDOWS),$(if $(shell awk 'BEGIN { exit !($w >= $(P_BAND_MIN_W)) }' && echo y),$w))))
P_BAND_WINS := $(if $(P_BAND_WINDOWS),$(foreach t,cs $(P_BAND_STAGES),$(addprefix $t-w,$(P_BAND_WINDOWS))))
P_CURVES := $(P_SAMPLES:%=$(P_RUN)/%/curve.txt)

# --- pass 1: samples and curves ----------------------------------------------
# $(call p_sample,NAME,N,SEED)
define p_sample
$(P_SAMPLE_DIR)/$1.gran: | $(call P_T,prepare)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-prepare -n $2 --seed $3$(if $(P_PREP_OPTS), $(P_PREP_OPTS)) -o $$@ -q
$(P_SAMPLE_DIR)/$1.info: $(call p_deps,$(P_SAMPLE_DIR)/$1.gran) | $(call P_T,convert)
	$(BIN)/gran-convert --info $$< -o $$@
$(P_RUN)/$1/curve.txt: $(call p_deps,$(P_SAMPLE_DIR)/$1.gran) | $(call P_T,biaxial)
	@mkdir -p $(P_RUN)/$1
	$$(LAUNCH) bash pipelines/pass1.sh $(BIN) $$< $(P_RUN)/$1 $(P_EPS) $(P_CURVE_EVERY) $(P_CKPT_EVERY) \
	    "$(P_KEEP_UNTIL)" "$(P_KEEP_EVERY)" $(P_THREADS) $(strip $(P_DEM))
endef
$(foreach s,$(P_SAMPLES),$(eval $(call p_sample,$s,$(P_N),$(shell echo $$(( $(P_SEED0) + 10#$(s:s%=%) ))))))
$(if $(P_BIG_N),$(eval $(call p_sample,big,$(P_BIG_N),$(P_BIG_SEED))))

# The ensemble's mean curve and its maxima (eps_cv, eps_peak, with errors over
# samples: the bootstrap from P_BOOT_MIN samples on).
$(P_O)/curves/mean.txt $(P_O)/curves/peaks.txt &: $(call p_deps,$(P_CURVES)) | $(call P_T,curve)
	@mkdir -p $(@D)
	$(BIN)/gran-curve --bin $(P_CURVE_EVERY) --smooth $(P_SMOOTH) --bootstrap $(P_BOOT) --min-bootstrap $(P_BOOT_MIN) \
	    --mean $(P_O)/curves/mean.txt -o $(P_O)/curves/peaks.txt $(P_IN)
$(P_O)/dmax.txt: $(call p_deps,$(P_SAMPLES:%=$(P_SAMPLE_DIR)/%.info))
	awk '$$1 == "diameter_max" && $$2 > m { m = $$2 } END { print m }' $(P_IN) > $@.tmp && mv $@.tmp $@

# --- stages: values computed by the run, re-read by make ------------------------
# stages.mk holds the stages placed from eps_cv and eps_peak (pipelines/stages.sh),
# stages-cs.mk the stage eps_cs fitted by the shear collapse (pipelines/stage_cs.sh),
# one 'P_STAGE_NAME := eps1' line each. In a real run make includes them, remakes
# them when their inputs changed and re-reads them (a restart), so every rule below
# sees the current values. Each stage also is a file, $(P_O)/stages/NAME (its eps1),
# on which its windows depend: make rewrites it only when its value changed, so the
# windows of unchanged stages are not recomputed. Under -n, -q and -t make remakes no
# makefile while reading: it reads the stage makefiles as they are, and the stage
# makefiles are ordinary targets of the goals that need them.
# Which goals need the stages, and which the fitted eps_cs too (the others, such as
# the tools, a sample or a pass-1 run, never start pass 1 through them):
P_CS_GOALS := figures summary fig6 fig7 pipe-fits $(P_STUDY_GOALS) $(P_F)/% $(P_O)/band.txt $(P_O)/fits/% \
    $(P_O)/stages/cs
P_STAGE_GOALS := $(P_CS_GOALS) fig1 fig2 fig4 fig5 fig-null pipe-windows \
    $(foreach d,win cg null map mean nullratio div shear stages,$(P_O)/$d/%)
P_GOAL_CS := $(filter $(P_CS_GOALS),$(MAKECMDGOALS))$(findstring /cs-w,$(MAKECMDGOALS))
P_STAGES_MK := $(P_O)/stages.mk
P_CS_MK := $(P_O)/stages-cs.mk
$(P_STAGES_MK): $(call p_deps,$(P_O)/curves/peaks.txt) pipelines/stages.sh
	bash pipelines/stages.sh $(P_O)/curves/peaks.txt "$(P_DIV_DELTAS)" "$(P_SHEAR_DELTAS)" $(P_BIG_W) "$(P_BAND_DELTAS)" > $@.tmp
	mv $@.tmp $@
$(P_CS_MK): $(call p_deps,$(P_O)/shear/collapse.txt) pipelines/stage_cs.sh
	bash pipelines/stage_cs.sh $(P_O)/shear/collapse.txt > $@.tmp
	mv $@.tmp $@
ifeq ($(P_DRY),)
ifneq ($(filter $(P_STAGE_GOALS),$(MAKECMDGOALS))$(P_GOAL_CS),)
include $(P_STAGES_MK)
# eps_cs needs windows at the stages, so it is made once those are known (the
# restart after stages.mk): a fresh run restarts twice, and converges.
ifneq ($(and $(P_GOAL_CS),$(P_STAGE_cv)),)
include $(P_CS_MK)
endif
endif
else
$(foreach f,$(wildcard $(P_STAGES_MK) $(P_CS_MK)),$(eval $(file <$f)))
endif
# A stage list that grew (a new Delta in the study) finds no value in the stage
# makefile read above: remake it (once; the restart then reads the new value).
P_STAGES_UNKNOWN := $(if $(wildcard $(P_STAGES_MK)),$(strip $(foreach s,$(P_STAGES),$(if $(P_STAGE_$s),,$s))))
$(P_STAGES_MK): $(if $(P_STAGES_UNKNOWN),pipe-force)
# A stage file: rewritten when its value (known) differs from the file's; made from
# the stage makefile when its value is not known yet (that makefile is then its
# prerequisite).
p_stage_mk = $(if $(filter cs,$1),$(P_CS_MK),$(P_STAGES_MK))
define p_stage_file
$(P_O)/stages/$1: $(if $(P_STAGE_$1),$(if $(filter-out $(P_STAGE_$1),$(if $(wildcard $(P_O)/stages/$1),$(file <$(P_O)/stages/$1),none)),pipe-force),$(call p_stage_mk,$1))
	@mkdir -p $$(@D)
	awk '$$$$1 == "P_STAGE_$1" { print $$$$3; f = 1 } END { exit !f }' $(call p_stage_mk,$1) > $$@.tmp && mv $$@.tmp $$@
endef
$(foreach s,$(P_STAGES) cs,$(eval $(call p_stage_file,$s)))

# --- pass 2: windows ---------------------------------------------------------
# The rattler choice: a file rewritten only when the choice changes (make compares
# it with the study's when it reads this, and writes it in the run), so changing it
# recomputes every triangle table and what follows. Created for the first time with
# the default (keep 2), it gets an old time stamp: tables made before the choice
# existed were made with keep.
P_RATTLER_FILE := $(P_O)/rattlers.txt
P_RATTLER_TEXT := $(P_RATTLERS) $(P_RATTLER_MIN)
P_RATTLER_NOW := $(if $(wildcard $(P_RATTLER_FILE)),$(file <$(P_RATTLER_FILE)))
ifneq ($(P_RATTLER_NOW),$(P_RATTLER_TEXT))
$(P_RATTLER_FILE): pipe-force
endif
$(P_RATTLER_FILE):
	@mkdir -p $(@D)
	echo '$(P_RATTLER_TEXT)' > $@
	$(if $(filter keep,$(P_RATTLERS)),$(if $(filter 2,$(P_RATTLER_MIN)),touch -d @0 $@))
P_GRAD_OPTS := --rattlers $(P_RATTLERS) --rattler-min-contacts $(P_RATTLER_MIN)
# The coarse-graining levels of a sample: down to about one triangle per cell of the
# full triangulation (2 N triangles), the same for every sample and rattler choice
# (gran-cg's own default counts the triangles kept, which varies when rattlers' are dropped).
p_level_count = $(shell awk 'BEGIN { t = 2 * $1; k = 0; while (4 ^ (k + 1) <= t) k++; print k + 1 }')
P_LEVELS := $(call p_level_count,$(P_N))
P_BIG_LEVELS := $(if $(P_BIG_N),$(call p_level_count,$(P_BIG_N)))
p_levels = $(if $(filter big,$1),$(P_BIG_LEVELS),$(P_LEVELS))
# $(call p_window,SAMPLE,STAGE,W): the triangle table of one window, then its
# coarse-grained table, its null-test table, and a map at level $4 (MAP-kK.txt).
define p_window
$(P_O)/win/$1/$2-w$3.tri: $(call p_deps,$(P_O)/stages/$2 $(P_RUN)/$1/curve.txt) $(P_RATTLER_FILE) | $(call P_T,biaxial diff grad)
	$$(LAUNCH) bash pipelines/window.sh $(BIN) $(P_SAMPLE_DIR)/$1.gran $(P_RUN)/$1/ckpt $(P_O)/stages/$2 $3 $$@ $(P_THREADS) \
	    "$(P_GRAD_OPTS)" $(P_DEM)
$(P_O)/cg/$1/$2-w$3.txt: $(call p_deps,$(P_O)/win/$1/$2-w$3.tri) | $(call P_T,cg)
	@mkdir -p $$(@D)
	$(BIN)/gran-cg --fields $(call p_fields,$2) --levels $(call p_levels,$1) $$< -o $$@
$(P_O)/null/$1/$2-w$3.txt: $(call p_deps,$(P_O)/win/$1/$2-w$3.tri) | $(call P_T,cg)
	@mkdir -p $$(@D)
	$(BIN)/gran-cg --fields $(call p_fields,$2) --levels $(call p_levels,$1) --shuffle $(P_SHUFFLE_SEED) --shuffles $(P_NSHUFFLES) $$< -o $$@
$(P_O)/map/$1/$2-w$3-k$4.txt: $(call p_deps,$(P_O)/win/$1/$2-w$3.tri) | $(call P_T,cg)
	@mkdir -p $$(@D)
	$(BIN)/gran-cg --fields $(call p_fields,$2) --map-level $4 --map $$@ $$< -o $$@.cg
	rm -f $$@.cg
endef
# Every (sample, window) pair any figure needs, each defined once.
P_WIN_SET := $(sort $(foreach s,$(P_SAMPLES),$(addprefix $s/,$(P_DIV_WINS) $(P_SHEAR_WINS))) \
    $(addprefix $(P_MAP_SAMPLE)/,cv-w$(P_SMALL_W) cs-w$(P_SMALL_W)) \
    $(foreach s,$(P_FIG7_SAMPLES),$(addprefix $s/,$(P_FIG7_WINS))) $(addprefix $(P_BIG)/,$(P_FIG2_WINS)) \
    $(foreach s,$(P_SAMPLES),$(addprefix $s/,$(P_BAND_WINS))))
p_level = $(if $(filter cs-w$(P_BIG_W),$2),$(call p_band_level,$1),$(if $(filter big,$1),$(P_BIG_MAP_LEVEL),$(P_MAP_LEVEL)))
p_band_level = $(shell echo $$(( $(if $(filter big,$1),$(P_BIG_MAP_LEVEL),$(P_MAP_LEVEL)) + 1 )))
p_win_words = $(subst /, ,$(subst -w, ,$1))
$(foreach t,$(P_WIN_SET),$(eval $(call p_window,$(word 1,$(call p_win_words,$t)),$(word 2,$(call p_win_words,$t)),$(word 3,$(call p_win_words,$t)),$(call p_level,$(word 1,$(call p_win_words,$t)),$(word 2,$(call p_win_words,$t))-w$(word 3,$(call p_win_words,$t))))))

# Ensemble means of one window over samples, tagged with the stage's eps1, and the
# samples themselves (.samples: the input of the collapse bootstrap, samples numbered
# in the same order at every stage). $(call p_mean,KIND,WIN,SAMPLES) with KIND cg or
# null. A single sample (the 45 000-grain one of fig7, the paper1 scale) has no
# ensemble error: its errors are 0, which plots but cannot weight a collapse fit.
define p_mean
$(P_O)/mean/$1/$2.txt $(P_O)/mean/$1/$2.samples &: $(call p_deps,$(foreach s,$3,$(P_O)/$1/$s/$2.txt) $(P_O)/stages/$(firstword $(subst -w, ,$2))) | $(call P_T,mean)
	@mkdir -p $$(@D)
	$(BIN)/gran-mean $(foreach s,$3,$(P_O)/$1/$s/$2.txt) --tag eps1=$$$$(cat $(P_O)/stages/$(firstword $(subst -w, ,$2))) \
	    --per-sample $(P_O)/mean/$1/$2.samples -o $(P_O)/mean/$1/$2.txt
endef
$(foreach k,cg null,$(foreach w,$(P_DIV_WINS) $(P_SHEAR_WINS),$(eval $(call p_mean,$k,$w,$(P_SAMPLES)))))
$(foreach w,$(P_FIG7_WINS),$(eval $(call p_mean,cg,$w,$(P_FIG7_SAMPLES))))
p_means = $(foreach w,$2,$(P_O)/mean/$1/$w.txt)

# The null test as a number: per small window, measured / reshuffled per level over
# the samples with a bootstrap error (gran-null), and its summary (FIELD_max_ratio,
# FIELD_onset_L, lengths in D_max). The critical stages of summary.txt: the
# divergence stage nearest eps_cv and the shear stage nearest the peak.
define p_ratio
$(P_O)/nullratio/$1.txt $(P_O)/nullratio/$1.sum &: $(call p_deps,$(foreach s,$(P_SAMPLES),$(P_O)/cg/$s/$1.txt $(P_O)/null/$s/$1.txt) $(P_O)/stages/$(firstword $(subst -w, ,$1)) $(P_O)/dmax.txt) | $(call P_T,null)
	@mkdir -p $$(@D)
	$(BIN)/gran-null $(foreach s,$(P_SAMPLES),$(P_O)/cg/$s/$1.txt) $(foreach s,$(P_SAMPLES),--null $(P_O)/null/$s/$1.txt) \
	    --tag eps1=$$$$(cat $(P_O)/stages/$(firstword $(subst -w, ,$1))) --length-unit $$$$(cat $(P_O)/dmax.txt) \
	    --summary $(P_O)/nullratio/$1.sum -o $(P_O)/nullratio/$1.txt
endef
$(foreach w,$(P_DIV_WINS) $(P_SHEAR_WINS),$(eval $(call p_ratio,$w)))
p_ratios = $(foreach w,$1,$(P_O)/nullratio/$w.txt)
P_NULL_DIV_WIN := d$(firstword $(sort $(P_DIV_DELTAS)))-w$(P_SMALL_W)
P_NULL_SHEAR_WIN := s$(firstword $(sort $(P_SHEAR_DELTAS)))-w$(P_SMALL_W)

# The prepared samples alone (scales and variants share them), and pass 1 alone.
.PHONY: acc-samples pipe-samples pipe-curves
acc-samples pipe-samples: $(P_SAMPLES:%=$(P_SAMPLE_DIR)/%.gran)
pipe-curves: $(P_CURVES)

# Every window that does not wait for the shear fit, with its tables and maps, and
# the curves: one sample through both passes (make SCALE=paper1 pipe-windows).
.PHONY: pipe-windows
P_PASS2 := $(foreach t,$(P_WIN_SET),$(if $(findstring /cs-w,$t),,$t))
pipe-windows: $(P_CURVES) $(foreach t,$(P_PASS2),$(P_O)/cg/$t.txt $(P_O)/null/$t.txt)

# --- scaling analysis ----------------------------------------------------------
P_DIV_MEANS := $(call p_means,cg,$(P_DIV_WINS))
P_SHEAR_MEANS := $(call p_means,cg,$(P_SHEAR_WINS))
# Errors of the fitted exponents: the bootstrap over whole samples (P_BOOT replicates)
# from P_BOOT_MIN samples on, the curvature rule of gran-collapse below that.
p_boot = $(if $(filter 1,$(shell test $(P_NSAMP) -ge $(P_BOOT_MIN) && echo 1)),--bootstrap $(P_BOOT) --samples $1)
$(P_O)/div/long.txt $(P_O)/div/samples.txt &: $(call p_deps,$(P_DIV_MEANS))
	@mkdir -p $(@D)
	cat $(P_IN) > $(P_O)/div/long.txt.tmp && cat $(P_IN:.txt=.samples) > $(P_O)/div/samples.txt
	mv $(P_O)/div/long.txt.tmp $(P_O)/div/long.txt
$(P_O)/shear/long.txt $(P_O)/shear/samples.txt &: $(call p_deps,$(P_SHEAR_MEANS))
	@mkdir -p $(@D)
	cat $(P_IN) > $(P_O)/shear/long.txt.tmp && cat $(P_IN:.txt=.samples) > $(P_O)/shear/samples.txt
	mv $(P_O)/shear/long.txt.tmp $(P_O)/shear/long.txt
$(P_O)/div/collapse.txt $(P_O)/div/collapsed.txt &: $(call p_deps,$(P_O)/div/long.txt $(P_O)/stages/cv) | $(call P_T,collapse)
	$(LAUNCH) $(BIN)/gran-collapse $< --y div --ec $$(cat $(P_O)/stages/cv) -q $(call p_boot,$(P_O)/div/samples.txt) \
	    $(call p_nofit,$$) --collapsed $(P_O)/div/collapsed.txt -o $(P_O)/div/collapse.txt
# L* of each shear curve (found = 0 where a curve has no crossover inside its scales)
# and the saturation: the saturated curves are left out of the shear collapse.
$(P_O)/shear/crossover.txt $(P_O)/shear/saturation.txt &: $(call p_deps,$(P_O)/shear/long.txt) | $(call P_T,crossover)
	$(BIN)/gran-crossover --y shear --allow-none $< --saturation $(P_O)/shear/saturation.txt -o $(P_O)/shear/crossover.txt
$(P_O)/shear/collapse.txt $(P_O)/shear/collapsed.txt &: $(call p_deps,$(P_O)/shear/long.txt $(P_O)/shear/saturation.txt) | $(call P_T,collapse)
	$(LAUNCH) $(BIN)/gran-collapse $< --y shear --fit-ec $(call p_boot,$(P_O)/shear/samples.txt) \
	    --max-eps $$(awk '$$1 == "max_eps" { print $$2 }' $(P_O)/shear/saturation.txt) \
	    --collapsed $(P_O)/shear/collapsed.txt -q -o $(P_O)/shear/collapse.txt
# The band of each sample's large-window shear map at eps_cs (gran-band: direction,
# existence test, FWHM and the map's resolution), one block per map. With P_BAND_CELL
# the maps have a fixed physical resolution: the finest dyadic level whose cell edge is
# at least P_BAND_CELL D_max (the level read from the triangle table's cell and D_max
# when the recipe runs), so that band widths compare across cell sizes; without it,
# one level finer than the study's map level.
ifneq ($(P_BAND_CELL),)
p_band_map = $(P_O)/map/$1/cs-w$(P_BIG_W)-band.txt
define p_bandmap
$(call p_band_map,$1): $(call p_deps,$(P_O)/win/$1/cs-w$(P_BIG_W).tri $(P_O)/dmax.txt) | $(call P_T,cg)
	@mkdir -p $$(@D)
	$(BIN)/gran-cg --fields shear --map-level $$$$(awk -v d="$$$$(cat $(P_O)/dmax.txt)" -v c=$(P_BAND_CELL) \
	    '$$$$1 == "#" && $$$$2 == "cell" { e = $$$$3 < $$$$4 ? $$$$3 : $$$$4; k = 0; while (e / 2 ^ (k + 1) >= c * d) k++; print k; f = 1; exit } \
	     END { exit !f }' $$<) --map $$@ $$< -o $$@.cg
	rm -f $$@.cg
endef
$(foreach s,$(P_FIG7_SAMPLES),$(eval $(call p_bandmap,$s)))
else
p_band_map = $(P_O)/map/$1/cs-w$(P_BIG_W)-k$(call p_band_level,$1).txt
endif
$(P_O)/band.txt: $(call p_deps,$(foreach s,$(P_FIG7_SAMPLES),$(call p_band_map,$s))) | $(call P_T,band)
	for f in $(P_IN); do $(BIN)/gran-band $$f; done > $@.tmp && mv $@.tmp $@

# --- figures -----------------------------------------------------------------
# Every figure: figures/SCALE/figN.png and a vector copy figN.pdf, from gnuplot.
P_GP = pipelines/plot.sh
P_FIGS := fig1 fig2 fig3 fig4 fig5 fig6 fig7 fig-null
.PHONY: figures summary $(P_FIGS)
$(foreach f,$(P_FIGS),$(eval $f: $(P_F)/$f.png $(P_F)/$f.pdf))
figures: $(P_FIGS) $(P_F)/summary.txt
# The numbers alone (what sweeps and the systematics compare): no figure drawn.
summary: $(P_F)/summary.txt
# The stage makefiles are current for every goal that uses them (make -q asks them too).
$(filter-out fig3,$(P_FIGS)) figures summary pipe-windows pipe-fits: $(P_STAGES_MK)
fig6 fig7 figures summary pipe-fits: $(P_CS_MK)

P_FIG1_IN := $(P_O)/curves/mean.txt $(P_O)/curves/peaks.txt $(P_STAGE_FILES)
$(P_F)/fig1.png $(P_F)/fig1.pdf &: $(call p_deps,$(P_FIG1_IN)) pipelines/fig1.gp pipelines/common.gp
	bash $(P_GP) fig1 $(P_O) $(P_F) "$(P_DIV_STAGES)" "$(P_SHEAR_STAGES)" $(P_BIG_W)

P_FIG2_IN := $(P_FIG2_WINS:%=$(P_O)/map/$(P_BIG)/%-k$(call p_level,$(P_BIG)).txt)
$(P_F)/fig2.png $(P_F)/fig2.pdf &: $(call p_deps,$(P_FIG2_IN)) pipelines/fig2.gp pipelines/common.gp pipelines/map.awk
	bash $(P_GP) fig2 $(P_O) $(P_F) $(P_BIG_MAP_LEVEL) $(P_BIG_W) $(P_FIG2_IN)

# fig3: one window on the shipped 2 500-grain sample, straight from its start.
$(P_O)/fig3/disp.txt: $(call p_deps,$(P_FIG3_SAMPLE)) | $(call P_T,biaxial diff)
	@rm -rf '$(P_O)/fig3/snap' && mkdir -p '$(P_O)/fig3/snap'
	echo $(P_FIG3_EPS) > $(P_O)/fig3/eps1
	$(LAUNCH) $(BIN)/gran-biaxial $< --until $$(awk 'BEGIN { print $(P_FIG3_EPS) + 1.02 * $(P_FIG3_W) + 2e-5 }') \
	    --curve $(P_O)/fig3/snap/curve.txt --curve-every 1 \
	    --snap-at $(P_FIG3_EPS) --window $(P_FIG3_W) --snap-dir $(P_O)/fig3/snap --inertial $(P_I) -q
	$(BIN)/gran-diff $(P_O)/fig3/snap/$$(awk '$$NF == "a" { print $$1 }' $(P_O)/fig3/snap/index.txt) \
	    $(P_O)/fig3/snap/$$(awk '$$NF == "b" { print $$1 }' $(P_O)/fig3/snap/index.txt) -o $@
	rm -rf '$(P_O)/fig3/snap'
$(P_O)/fig3/cg.txt: $(call p_deps,$(P_O)/fig3/disp.txt) $(P_RATTLER_FILE) | $(call P_T,grad cg)
	$(BIN)/gran-grad $< $(P_GRAD_OPTS) -q | $(BIN)/gran-cg - -o $@
$(P_F)/fig3.png $(P_F)/fig3.pdf &: $(call p_deps,$(P_O)/fig3/disp.txt $(P_O)/fig3/cg.txt) pipelines/fig3.gp pipelines/common.gp
	bash $(P_GP) fig3 $(P_O) $(P_F)

P_FIG4_IN := $(P_DIV_MEANS) $(P_O)/curves/mean.txt $(P_O)/map/$(P_MAP_SAMPLE)/cv-w$(P_SMALL_W)-k$(P_MAP_LEVEL).txt $(P_O)/dmax.txt
$(P_F)/fig4.png $(P_F)/fig4.pdf &: $(call p_deps,$(P_FIG4_IN)) pipelines/fig4.gp pipelines/common.gp pipelines/norm.awk pipelines/map.awk
	bash $(P_GP) fig4 $(P_O) $(P_F) $(P_MAP_LEVEL) "$(P_DIV_DELTAS)" $(P_FIG4_IN)

P_FIG5_IN := $(P_O)/div/collapse.txt $(P_O)/div/collapsed.txt
$(P_F)/fig5.png $(P_F)/fig5.pdf &: $(call p_deps,$(P_FIG5_IN)) pipelines/fig5.gp pipelines/common.gp
	bash $(P_GP) fig5 $(P_O) $(P_F) div

P_FIG6_IN := $(P_SHEAR_MEANS) $(P_O)/shear/collapse.txt $(P_O)/shear/collapsed.txt $(P_O)/shear/saturation.txt \
    $(P_O)/map/$(P_MAP_SAMPLE)/cs-w$(P_SMALL_W)-k$(P_MAP_LEVEL).txt $(P_O)/dmax.txt
$(P_F)/fig6.png $(P_F)/fig6.pdf &: $(call p_deps,$(P_FIG6_IN)) pipelines/fig6.gp pipelines/common.gp pipelines/norm.awk pipelines/map.awk
	bash $(P_GP) fig6 $(P_O) $(P_F) $(P_MAP_LEVEL) "$(P_SHEAR_DELTAS)" $(P_FIG6_IN)

P_FIG7_IN := $(call p_means,cg,$(P_FIG7_WINS)) $(P_O)/dmax.txt
$(P_F)/fig7.png $(P_F)/fig7.pdf &: $(call p_deps,$(P_FIG7_IN)) pipelines/fig7.gp pipelines/common.gp pipelines/norm.awk
	bash $(P_GP) fig7 $(P_O) $(P_F) "$(P_FIG7_WINDOWS)" $(P_FIG7_IN)

P_NULL_IN := $(P_DIV_MEANS) $(call p_means,null,$(P_DIV_WINS)) $(P_SHEAR_MEANS) $(call p_means,null,$(P_SHEAR_WINS)) $(P_O)/dmax.txt \
    $(call p_ratios,$(P_DIV_WINS) $(P_SHEAR_WINS))
$(P_F)/fig-null.png $(P_F)/fig-null.pdf &: $(call p_deps,$(P_NULL_IN)) pipelines/fig-null.gp pipelines/common.gp pipelines/norm.awk
	bash $(P_GP) fig-null $(P_O) $(P_F) "$(P_DIV_STAGES)" "$(P_SHEAR_STAGES)" $(P_SMALL_W)

P_SUMMARY_IN := $(P_O)/curves/peaks.txt $(P_O)/div/collapse.txt $(P_O)/shear/collapse.txt \
    $(P_O)/shear/saturation.txt $(P_O)/band.txt $(P_O)/dmax.txt \
    $(P_O)/nullratio/$(P_NULL_DIV_WIN).sum $(P_O)/nullratio/$(P_NULL_SHEAR_WIN).sum $(P_RATTLER_FILE)
$(P_F)/summary.txt: $(call p_deps,$(P_SUMMARY_IN)) pipelines/summary.sh pipelines/summary_lib.sh
	@mkdir -p $(@D)
	{ bash pipelines/summary.sh $(P_SUMMARY_IN) && bash pipelines/summary_observables.sh $(P_OBS_IN); } > $@.tmp && mv $@.tmp $@

# --- fit-choice variants (make systematics) -------------------------------------
# The same ensemble means refitted with one choice of the collapse changed; every
# other number of their summary is the scale's own. lmin2: points from L = 2 D_max
# on; norm-mesh: each curve divided by its mesh value first (the collapse's former
# default: the raw means are the default now, so a no-normalisation variant would be
# the baseline itself); line: gran-collapse --local-fit line (straight interpolants
# between the points instead of cubic Hermite ones; 'quadratic' is the cubic default).
P_FITS := lmin2 norm-mesh line
p_fit_opts = $(if $(filter lmin2,$1),--l-min $$$$(awk '{ print 2 * $$$$1 }' $(P_O)/dmax.txt),$(if $(filter norm-mesh,$1),--normalize mesh,--local-fit line))
define p_fit
$(P_O)/fits/$1/div.txt: $(call p_deps,$(P_O)/div/long.txt $(P_O)/stages/cv $(P_O)/dmax.txt) | $(call P_T,collapse)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-collapse $$< --y div --ec $$$$(cat $(P_O)/stages/cv) -q $(call p_boot,$(P_O)/div/samples.txt) \
	    $(call p_nofit,$$$$) $(call p_fit_opts,$1) -o $$@
$(P_O)/fits/$1/shear.txt: $(call p_deps,$(P_O)/shear/long.txt $(P_O)/shear/saturation.txt $(P_O)/dmax.txt) | $(call P_T,collapse)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-collapse $$< --y shear --fit-ec $(call p_boot,$(P_O)/shear/samples.txt) \
	    --max-eps $$$$(awk '$$$$1 == "max_eps" { print $$$$2 }' $(P_O)/shear/saturation.txt) $(call p_fit_opts,$1) -q -o $$@
$(P_O)/fits/$1/summary.txt: $(call p_deps,$(P_O)/fits/$1/div.txt $(P_O)/fits/$1/shear.txt $(P_SUMMARY_IN)) pipelines/summary.sh pipelines/summary_lib.sh
	bash pipelines/summary.sh $(P_O)/curves/peaks.txt $(P_O)/fits/$1/div.txt $(P_O)/fits/$1/shear.txt \
	    $(wordlist 4,99,$(P_SUMMARY_IN)) > $$@.tmp && mv $$@.tmp $$@
endef
$(foreach f,$(P_FITS),$(eval $(call p_fit,$f)))
.PHONY: pipe-fits
pipe-fits: $(P_FITS:%=$(P_O)/fits/%/summary.txt)


# --- the cost of a study ---------------------------------------------------------
# make pipe-cost: the estimated CPU time of what the study's summary still needs, from
# the C++ cost model (pipelines/cost.sh: gran-prepare --plan, gran-biaxial --plan, the
# same code that sets a run's time step). A window re-runs on average half the
# kept-checkpoint interval below its stage, then its width. Its recipe also runs under
# make -n (it only prints), so that make -n sweep shows every setting's cost.
.PHONY: pipe-cost
P_SUMMARY_WINS := $(sort $(foreach s,$(P_SAMPLES),$(addprefix $s/,$(P_DIV_WINS) $(P_SHEAR_WINS))) $(foreach s,$(P_FIG7_SAMPLES),$s/cs-w$(P_BIG_W)))
p_todo = $(words $(filter-out $(wildcard $1),$1)) $(words $1)
p_big = $(filter big/%,$1)
p_small = $(filter-out big/%,$1)
P_COST_WSTRAIN := $(shell awk 'BEGIN { print $(or $(P_KEEP_EVERY),$(P_CKPT_EVERY)) / 2 + 1.02 * $(P_SMALL_W) + 2e-5 }')
# A window wider than P_SMALL_W (fig7's, the band's, P_BIG_W) runs its own width: one
# 'window:STRAIN' line per width, STRAIN the re-run below the stage plus the width.
P_COST_WIDE := $(filter-out $(P_SMALL_W),$(sort $(P_FIG7_WINDOWS) $(P_BIG_W)))
p_cost_strain = $(shell awk 'BEGIN { print $(or $(P_KEEP_EVERY),$(P_CKPT_EVERY)) / 2 + 1.02 * $1 + 2e-5 }')
p_tri = $(addprefix $(P_O)/win/,$(addsuffix .tri,$1))
p_narrow = $(filter-out $(foreach w,$(P_COST_WIDE),%-w$w),$1)
# $(call p_cost_windows,GRAINS,WINS): the window lines of one sample size.
p_cost_windows = 'window $1 $(call p_todo,$(call p_tri,$(call p_narrow,$2)))' \
    $(foreach w,$(P_COST_WIDE),$(if $(filter %-w$w,$2),'window:$(call p_cost_strain,$w) $1 $(call p_todo,$(call p_tri,$(filter %-w$w,$2)))'))
pipe-cost: | $(call P_T,prepare biaxial)
	+@printf '%s\n' 'prep $(P_N) $(call p_todo,$(P_SAMPLES:%=$(P_SAMPLE_DIR)/%.gran))' \
	    'run $(P_N) $(call p_todo,$(P_CURVES))' \
	    $(call p_cost_windows,$(P_N),$(call p_small,$(P_SUMMARY_WINS))) \
	    $(if $(P_SUCC_TRI1),'window $(P_N) $(call p_todo,$(P_SUCC_TRI1))') \
	    $(if $(P_BIG_N),'prep $(P_BIG_N) $(call p_todo,$(P_SAMPLE_DIR)/big.gran)' 'run $(P_BIG_N) $(call p_todo,$(P_RUN)/big/curve.txt)' \
	    $(call p_cost_windows,$(P_BIG_N),$(call p_big,$(P_SUMMARY_WINS)))) | \
	    bash pipelines/cost.sh $(P_NAME) $(BIN) '$(strip $(P_PREP_OPTS))' '$(strip $(P_DEM))' '$(P_D_MAX)' $(P_EPS) $(P_COST_WSTRAIN)

# Issue 26's observables (the critical stage's slope, the null's and the fluctuation's
# collapses, xi, the plateau, the band crossover): pipelines/observables.mk.
P_FIGURES_READ := 1
include pipelines/observables.mk
