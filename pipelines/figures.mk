# Figure pipelines (DESIGN section 8): make fig1 ... fig7, fig-null, figures.
# Make does the scheduling: every sample, curve and strain window is its own
# target, so `make -j` runs the ensemble in parallel and a second run does nothing.
#
#   make figures                  quick scale (default SCALE=quick)
#   make -j2 figures SCALE=paper  the study: 50 x 10 000 grains + one 45 000-grain sample
#   make figures LAUNCH='srun -n1 -c1'   wrap every expensive job in a launcher
#
# Pass 1: each sample is prepared and loaded to P_EPS, writing its curve and
# keeping checkpoints. The ensemble's mean curve gives eps_cv and eps_peak, and
# the stages are placed relative to them (one small file per stage holding its
# eps1, rewritten only when the value changes). Pass 2: each window resumes from
# the latest checkpoint below its stage (exact resume) and keeps only the triangle
# table of the pair's displacement gradients; the rest is cheap table work.

SCALE ?= quick
LAUNCH ?=
# A variant scale changes one choice of a base scale: BASE_PARAM_VALUE, for example
# sys_inertial_2e-4 (make sweep, make systematics, make fss name them; see below).
P_SCALE_WORDS := $(subst _, ,$(SCALE))
P_BASE := $(firstword $(P_SCALE_WORDS))
P_VPARAM := $(word 2,$(P_SCALE_WORDS))
P_VVALUE := $(word 3,$(P_SCALE_WORDS))
# OUT_ROOT, FIG_ROOT: where every scale's output and shipped figures go (the tests
# move them to a temporary folder; PIPE_OUT and PIPE_FIG name one scale's alone).
OUT_ROOT ?= out
FIG_ROOT ?= figures
PIPE_OUT ?= $(OUT_ROOT)/$(SCALE)
PIPE_FIG ?= $(if $(P_VPARAM),$(OUT_ROOT)/$(SCALE)/figures,$(FIG_ROOT)/$(SCALE))

# Scale parameters. Everything that changes results is set here per scale, and
# the scale names the output folders; make a new scale rather than overriding one.
#   P_NSAMP P_N P_SEED0  ensemble: samples s01.. of N grains, seed P_SEED0 + k
#   P_I                  inertial number of the biaxial runs
#   P_EPS                pass 1 runs (curves, checkpoints) stop at this eps1
#   P_CURVE_EVERY        curve output interval in eps1 (also the binning of the mean)
#   P_SMOOTH             half width (eps1) of the running mean used to find maxima
#   P_CKPT_EVERY         kept-checkpoint interval: a window runs at most this far extra
#   P_DIV_DELTAS         divergence stages eps1 = eps_cv (1 - D)
#   P_SHEAR_DELTAS       shear stages eps1 = eps_peak (1 - D)
#   P_SMALL_W P_BIG_W    the small window and the large one (fig2, band width)
#   P_FIG7_WINDOWS       windows of the window-size study at eps_cs
#   P_BIG_N P_BIG_SEED   the large sample of fig2 and fig7 (P_BIG_N empty: use s01)
#   P_MAP_LEVEL          coarse-graining level of the ensemble maps (fig4, fig6; the
#                        band width is measured one level finer)
#   P_BIG_MAP_LEVEL      level of the large sample's maps (fig2)
#   P_FIG3_EPS P_FIG3_W  fig3's window on the shipped 2 500-grain sample
#   P_THREADS            threads per DEM job (make -j runs jobs side by side)
#   P_BOOT P_BOOT_MIN    bootstrap replicates over samples for the errors of eps_cv,
#                        eps_peak and the exponents, used from P_BOOT_MIN samples on
#   P_RATTLERS           the rattler choice of every triangle table (gran-grad --rattlers:
#                        keep, drop-triangles, drop-grains) and P_RATTLER_MIN its
#                        --rattler-min-contacts; both recorded in $(P_O)/rattlers.txt, on
#                        which every triangle table depends, so choices never mix
#   P_NSHUFFLES          shuffles per window of the null test (gran-cg --shuffles)
#   P_KEEP_UNTIL P_KEEP_EVERY  pass 1 keeps checkpoints every P_KEEP_EVERY up to eps1 =
#                        P_KEEP_UNTIL (where the stages lie), then every P_CKPT_EVERY:
#                        a window then re-runs at most P_KEEP_EVERY of strain
#   P_INTEGRATOR P_DT    integrator and time-step factor of the biaxial runs
#                        (empty: gran-biaxial's defaults)
#   P_PREP               extra gran-prepare options
#   P_SAMPLE_DIR         where the prepared samples go (scales may share them)
ifneq ($(filter $(P_BASE),paper paper1 sys),)
P_I := 5e-5
P_EPS := 0.015
P_CURVE_EVERY := 5e-5
P_SMOOTH := 1e-3
P_CKPT_EVERY := 1e-3
P_KEEP_UNTIL := 0.011
P_KEEP_EVERY := 2.5e-4
P_DIV_DELTAS := 0.9 0.8 0.6 0.4 0.3 0.2 0.1 0.05
P_SHEAR_DELTAS := 0.9 0.8 0.6 0.4 0.3 0.2 0.1 0.05 0
# Velocity Verlet at c = 0.3: 2.5 times less CPU than Gear at c = 0.1 for shifts
# within those of an equally accurate twin run (bench/results/accuracy-exponents.txt).
P_INTEGRATOR := verlet
P_DT := 0.3
# FIRE preparation: 10 times cheaper than damped dynamics (bench/results/prepare.txt);
# its packings are slightly looser (docs/dem.md), which the study states.
P_PREP := --method fire
P_N := 10000
P_MAP_LEVEL := 5
P_THREADS := 1
# The study leaves out the triangles that touch a rattler: with them, their cage
# motion swamps the correlations (bench/results/systematics.txt: on 16 x 10 000 the
# null ratios rise from 1.30 and 1.07 to 1.68 and 1.32, both ways of dropping them
# agree, and nu_v becomes determined). sys keeps the method's choice as the
# systematics baseline.
ifneq ($(P_BASE),sys)
P_RATTLERS := drop-triangles
endif
ifeq ($(P_BASE),paper)
P_NSAMP := 50
P_BIG_N := 45000
P_BIG_MAP_LEVEL := 6
else ifeq ($(P_BASE),sys)
# sys: the paper's physics on 16 samples, the base of make systematics, sweep, fss
# (pipelines/studies.mk); its own figures stay under out/.
P_NSAMP := 16
P_BIG_MAP_LEVEL := 5
PIPE_FIG := $(OUT_ROOT)/$(SCALE)/figures
else
# paper1: one paper-scale sample through both passes (timing the study on a machine).
P_NSAMP := 1
P_BIG_MAP_LEVEL := 5
endif
else ifeq ($(P_BASE),tiny)
# The end-to-end test (pipelines/test.mk): seconds, not physics.
P_NSAMP := 2
P_N := 300
P_I := 4e-4
P_EPS := 0.02
P_CURVE_EVERY := 5e-4
P_SMOOTH := 1e-3
P_CKPT_EVERY := 4e-3
P_KEEP_UNTIL := 0.01
P_KEEP_EVERY := 1e-3
P_DIV_DELTAS := 0.8 0.5 0.2
P_SHEAR_DELTAS := 0.8 0.5 0.3 0.15 0
P_FIG7_WINDOWS := 5e-6 1e-4 2.4e-3
P_MAP_LEVEL := 3
P_BIG_MAP_LEVEL := 3
P_FIG3_EPS := 2e-3
P_THREADS := 1
else ifeq ($(P_BASE),quick)
P_NSAMP := 5
P_N := 1000
P_I := 1e-4
P_EPS := 0.02
P_CURVE_EVERY := 1e-4
P_SMOOTH := 2e-3
P_CKPT_EVERY := 2e-3
P_DIV_DELTAS := 0.8 0.6 0.4 0.3 0.2 0.1
P_SHEAR_DELTAS := 0.8 0.6 0.4 0.3 0.2 0.1 0.05 0
P_MAP_LEVEL := 4
P_BIG_MAP_LEVEL := 4
P_THREADS := 1
P_INTEGRATOR := verlet
P_DT := 0.3
# As the paper scale: the triangles touching a rattler left out.
P_RATTLERS := drop-triangles
else ifneq ($(filter acc-%,$(P_BASE)),)
# The exponent accuracy benchmark (make bench-accuracy-exponents): SCALE=acc-INTEGRATOR-C
# runs the paper's physics on 16 samples of 2 500 grains (shared by every setting)
# with that integrator and time-step factor; its figures stay under out/.
P_NSAMP := 16
P_N := 2500
P_I := 5e-5
P_EPS := 0.013
P_CURVE_EVERY := 5e-5
P_SMOOTH := 1e-3
P_CKPT_EVERY := 1e-3
P_KEEP_UNTIL := 0.011
P_KEEP_EVERY := 2.5e-4
P_DIV_DELTAS := 0.9 0.8 0.6 0.4 0.3 0.2 0.1 0.05
P_SHEAR_DELTAS := 0.9 0.8 0.6 0.4 0.3 0.2 0.1 0.05 0
P_MAP_LEVEL := 4
P_BIG_MAP_LEVEL := 4
P_THREADS := 1
P_INTEGRATOR := $(word 2,$(subst -, ,$(P_BASE)))
P_DT := $(word 3,$(subst -, ,$(P_BASE)))
P_SAMPLE_DIR := out/acc-samples
P_PREP := --method md
PIPE_FIG := out/$(SCALE)/figures
else ifneq ($(filter fig% figures pipe-%,$(MAKECMDGOALS)),)
$(error SCALE must be quick, paper, paper1, sys, tiny or acc-INTEGRATOR-C, or BASE_PARAM_VALUE (got '$(SCALE)'))
endif
P_RUN := $(PIPE_OUT)/run
P_DEM_EXTRA :=
P_PREP_EXTRA :=
include pipelines/variants.inc
ifeq ($(P_NSAMP),1)
ifneq ($(filter fig5 fig6 fig7 figures,$(MAKECMDGOALS)),)
$(error SCALE=$(SCALE) has a single sample: the collapse fits behind fig5, fig6, fig7 need an ensemble; make pipe-windows fig1 fig2 fig3 fig4 fig-null)
endif
endif
P_SEED0 ?= 1000
P_BIG_SEED ?= 4500
P_SMALL_W ?= 5e-6
P_BIG_W ?= 2.4e-3
P_FIG7_WINDOWS ?= 5e-6 1.7e-5 5.7e-5 2e-4 6.8e-4 2.4e-3
P_FIG3_EPS ?= 5e-3
P_FIG3_W ?= 1e-3
P_SHUFFLE_SEED ?= 77
P_BOOT ?= 200
P_BOOT_MIN ?= 5
P_NSHUFFLES ?= 8
P_RATTLERS ?= keep
P_RATTLER_MIN ?= 2
ifneq ($(filter-out keep drop-triangles drop-grains,$(P_RATTLERS)),)
$(error P_RATTLERS must be keep, drop-triangles or drop-grains (got '$(P_RATTLERS)'))
endif
P_FIG3_SAMPLE := data_samples/pipe/fig3-2500.gran

P_O := $(PIPE_OUT)
P_F := $(PIPE_FIG)
P_SAMPLES := $(shell seq -f 's%02g' 1 $(P_NSAMP))
P_MAP_SAMPLE := s01
P_BIG := $(if $(P_BIG_N),big,s01)
P_FIG7_SAMPLES := $(if $(P_BIG_N),big,$(P_SAMPLES))
P_SAMPLE_DIR ?= $(P_O)/samples
P_DEM := --inertial $(P_I) $(if $(P_INTEGRATOR),--integrator $(P_INTEGRATOR)) $(if $(P_DT),--dt-factor $(P_DT)) $(P_DEM_EXTRA)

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
P_STAGES := cv peak $(P_DIV_STAGES) $(P_SHEAR_STAGES) $(P_FIG2_STAGES)
P_STAGE_FILES := $(addprefix $(P_O)/stages/,$(P_STAGES))
p_fields = $(if $(filter d% cv,$1),div,shear)
P_DIV_WINS := $(addsuffix -w$(P_SMALL_W),$(P_DIV_STAGES))
P_SHEAR_WINS := $(addsuffix -w$(P_SMALL_W),$(P_SHEAR_STAGES))
P_FIG7_WINS := $(addprefix cs-w,$(P_FIG7_WINDOWS))
P_FIG2_WINS := $(addsuffix -w$(P_BIG_W),$(P_FIG2_STAGES))
P_CURVES := $(P_SAMPLES:%=$(P_RUN)/%/curve.txt)

# --- pass 1: samples and curves ----------------------------------------------
# $(call p_sample,NAME,N,SEED)
define p_sample
$(P_SAMPLE_DIR)/$1.gran: | $(call P_T,prepare)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-prepare -n $2 --seed $3 $(P_PREP) $(P_PREP_EXTRA) -o $$@ -q
$(P_SAMPLE_DIR)/$1.info: $(call p_deps,$(P_SAMPLE_DIR)/$1.gran) | $(call P_T,convert)
	$(BIN)/gran-convert --info $$< -o $$@
$(P_RUN)/$1/curve.txt: $(call p_deps,$(P_SAMPLE_DIR)/$1.gran) | $(call P_T,biaxial)
	@mkdir -p $(P_RUN)/$1
	$$(LAUNCH) bash pipelines/pass1.sh $(BIN) $$< $(P_RUN)/$1 $(P_EPS) $(P_CURVE_EVERY) $(P_CKPT_EVERY) \
	    "$(P_KEEP_UNTIL)" "$(P_KEEP_EVERY)" $(P_THREADS) $(P_DEM)
endef
$(foreach s,$(P_SAMPLES),$(eval $(call p_sample,$s,$(P_N),$(shell echo $$(( $(P_SEED0) + 10#$(s:s%=%) ))))))
$(if $(P_BIG_N),$(eval $(call p_sample,big,$(P_BIG_N),$(P_BIG_SEED))))

# The ensemble's mean curve and its maxima (eps_cv, eps_peak, with errors over
# samples: the bootstrap from P_BOOT_MIN samples on), then the stages.
$(P_O)/curves/mean.txt $(P_O)/curves/peaks.txt &: $(call p_deps,$(P_CURVES)) | $(call P_T,curve)
	@mkdir -p $(@D)
	$(BIN)/gran-curve --bin $(P_CURVE_EVERY) --smooth $(P_SMOOTH) --bootstrap $(P_BOOT) --min-bootstrap $(P_BOOT_MIN) \
	    --mean $(P_O)/curves/mean.txt -o $(P_O)/curves/peaks.txt $(P_IN)
P_STAGES_SH = bash pipelines/stages.sh $(P_O)/stages $(P_O)/curves/peaks.txt "$(P_DIV_DELTAS)" "$(P_SHEAR_DELTAS)" $(P_BIG_W)
$(P_O)/stages.stamp: $(call p_deps,$(P_O)/curves/peaks.txt) pipelines/stages.sh
	$(P_STAGES_SH)
	touch $@
# A stage file changes only with its value; the stamp (order-only) keeps it current.
$(P_STAGE_FILES): | $(P_O)/stages.stamp
	$(P_STAGES_SH)
$(P_O)/dmax.txt: $(call p_deps,$(P_SAMPLES:%=$(P_SAMPLE_DIR)/%.info))
	awk '$$1 == "diameter_max" && $$2 > m { m = $$2 } END { print m }' $(P_IN) > $@.tmp && mv $@.tmp $@

# --- pass 2: windows ---------------------------------------------------------
# The rattler choice: a file rewritten (here, when make reads this) only when the
# choice changes, so changing it recomputes every triangle table and what follows.
# Created for the first time with the default (keep 2), it gets an old time stamp:
# tables made before the choice existed were made with keep.
P_RATTLER_FILE := $(P_O)/rattlers.txt
P_RATTLER_TEXT := $(P_RATTLERS) $(P_RATTLER_MIN)
$(if $(wildcard $(P_O)),$(shell { echo '$(P_RATTLER_TEXT)' | cmp -s - $(P_RATTLER_FILE) 2>/dev/null; } || \
    { [ ! -e $(P_RATTLER_FILE) ] && [ '$(P_RATTLER_TEXT)' = 'keep 2' ] && echo 'keep 2' > $(P_RATTLER_FILE) && touch -d @0 $(P_RATTLER_FILE); } || \
    echo '$(P_RATTLER_TEXT)' > $(P_RATTLER_FILE)))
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
$(P_O)/win/$1/$2-w$3.tri: $(call p_deps,$(P_O)/stages/$2 $(P_RUN)/$1/curve.txt) $(P_RATTLER_FILE) | $(P_O)/stages.stamp $(call P_T,biaxial diff grad)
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
    $(foreach s,$(P_FIG7_SAMPLES),$(addprefix $s/,$(P_FIG7_WINS))) $(addprefix $(P_BIG)/,$(P_FIG2_WINS)))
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
	    --collapsed $(P_O)/div/collapsed.txt -o $(P_O)/div/collapse.txt
# L* of each shear curve (found = 0 where a curve has no crossover inside its scales)
# and the saturation: the saturated curves are left out of the shear collapse.
$(P_O)/shear/crossover.txt $(P_O)/shear/saturation.txt &: $(call p_deps,$(P_O)/shear/long.txt) | $(call P_T,crossover)
	$(BIN)/gran-crossover --y shear --allow-none $< --saturation $(P_O)/shear/saturation.txt -o $(P_O)/shear/crossover.txt
$(P_O)/shear/collapse.txt $(P_O)/shear/collapsed.txt &: $(call p_deps,$(P_O)/shear/long.txt $(P_O)/shear/saturation.txt) | $(call P_T,collapse)
	$(LAUNCH) $(BIN)/gran-collapse $< --y shear --fit-ec $(call p_boot,$(P_O)/shear/samples.txt) \
	    --max-eps $$(awk '$$1 == "max_eps" { print $$2 }' $(P_O)/shear/saturation.txt) \
	    --collapsed $(P_O)/shear/collapsed.txt -q -o $(P_O)/shear/collapse.txt
# eps_cs is a stage too (the shear map, the window-size study), set by the fit.
$(P_O)/stages-cs.stamp: $(call p_deps,$(P_O)/shear/collapse.txt)
	bash pipelines/stage_cs.sh $(P_O)/stages $<
	touch $@
$(P_O)/stages/cs: | $(P_O)/stages-cs.stamp
	bash pipelines/stage_cs.sh $(P_O)/stages $(P_O)/shear/collapse.txt
# The band of each sample's large-window shear map at eps_cs (gran-band: direction,
# existence test, FWHM and the map's resolution), one block per map.
$(P_O)/band.txt: $(call p_deps,$(foreach s,$(P_FIG7_SAMPLES),$(P_O)/map/$s/cs-w$(P_BIG_W)-k$(call p_band_level,$s).txt)) | $(call P_T,band)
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

P_FIG1_IN := $(P_O)/curves/mean.txt $(P_O)/curves/peaks.txt $(P_STAGE_FILES)
$(P_F)/fig1.png $(P_F)/fig1.pdf &: $(call p_deps,$(P_FIG1_IN)) pipelines/fig1.gp pipelines/common.gp
	bash $(P_GP) fig1 $(P_O) $(P_F) "$(P_DIV_STAGES)" "$(P_SHEAR_STAGES)" $(P_BIG_W)

P_FIG2_IN := $(P_FIG2_WINS:%=$(P_O)/map/$(P_BIG)/%-k$(call p_level,$(P_BIG)).txt)
$(P_F)/fig2.png $(P_F)/fig2.pdf &: $(call p_deps,$(P_FIG2_IN)) pipelines/fig2.gp pipelines/common.gp pipelines/map.awk
	bash $(P_GP) fig2 $(P_O) $(P_F) $(P_BIG_MAP_LEVEL) $(P_BIG_W) $(P_FIG2_IN)

# fig3: one window on the shipped 2 500-grain sample, straight from its start.
$(P_O)/fig3/disp.txt: $(call p_deps,$(P_FIG3_SAMPLE)) | $(call P_T,biaxial diff)
	@rm -rf $(P_O)/fig3/snap && mkdir -p $(P_O)/fig3/snap
	echo $(P_FIG3_EPS) > $(P_O)/fig3/eps1
	$(LAUNCH) $(BIN)/gran-biaxial $< --until $$(awk 'BEGIN { print $(P_FIG3_EPS) + 1.02 * $(P_FIG3_W) + 2e-5 }') \
	    --curve $(P_O)/fig3/snap/curve.txt --curve-every 1 \
	    --snap-at $(P_FIG3_EPS) --window $(P_FIG3_W) --snap-dir $(P_O)/fig3/snap --inertial $(P_I) -q
	$(BIN)/gran-diff $(P_O)/fig3/snap/$$(awk '$$NF == "a" { print $$1 }' $(P_O)/fig3/snap/index.txt) \
	    $(P_O)/fig3/snap/$$(awk '$$NF == "b" { print $$1 }' $(P_O)/fig3/snap/index.txt) -o $@
	rm -rf $(P_O)/fig3/snap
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
$(P_F)/summary.txt: $(call p_deps,$(P_SUMMARY_IN)) pipelines/summary.sh
	@mkdir -p $(@D)
	bash pipelines/summary.sh $(P_SUMMARY_IN) > $@.tmp && mv $@.tmp $@

# --- fit-choice variants (make systematics) -------------------------------------
# The same ensemble means refitted with one choice of the collapse changed; every
# other number of their summary is the scale's own. lmin2: points from L = 2 D_max
# on (still normalised by the mesh value); norm-none: no normalisation; quadratic:
# gran-collapse --local-fit quadratic.
P_FITS := lmin2 norm-none quadratic
p_fit_opts = $(if $(filter lmin2,$1),--l-min $$$$(awk '{ print 2 * $$$$1 }' $(P_O)/dmax.txt),$(if $(filter norm-none,$1),--normalize none,--local-fit quadratic))
define p_fit
$(P_O)/fits/$1/div.txt: $(call p_deps,$(P_O)/div/long.txt $(P_O)/stages/cv $(P_O)/dmax.txt) | $(call P_T,collapse)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-collapse $$< --y div --ec $$$$(cat $(P_O)/stages/cv) -q $(call p_boot,$(P_O)/div/samples.txt) \
	    $(call p_fit_opts,$1) -o $$@
$(P_O)/fits/$1/shear.txt: $(call p_deps,$(P_O)/shear/long.txt $(P_O)/shear/saturation.txt $(P_O)/dmax.txt) | $(call P_T,collapse)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-collapse $$< --y shear --fit-ec $(call p_boot,$(P_O)/shear/samples.txt) \
	    --max-eps $$$$(awk '$$$$1 == "max_eps" { print $$$$2 }' $(P_O)/shear/saturation.txt) $(call p_fit_opts,$1) -q -o $$@
$(P_O)/fits/$1/summary.txt: $(call p_deps,$(P_O)/fits/$1/div.txt $(P_O)/fits/$1/shear.txt $(P_SUMMARY_IN)) pipelines/summary.sh
	bash pipelines/summary.sh $(P_O)/curves/peaks.txt $(P_O)/fits/$1/div.txt $(P_O)/fits/$1/shear.txt \
	    $(wordlist 4,99,$(P_SUMMARY_IN)) > $$@.tmp && mv $$@.tmp $$@
endef
$(foreach f,$(P_FITS),$(eval $(call p_fit,$f)))
.PHONY: pipe-fits
pipe-fits: $(P_FITS:%=$(P_O)/fits/%/summary.txt)

# --- what a study asks of a scale (pipelines/studies.mk) --------------------------
# pipe-value PARAM=...: this scale's own value of a variant parameter (the tools'
# defaults where the scale sets none); pipe-cost: the estimated CPU time of what
# its summary still needs, from the paper run's measured costs (README: prep
# 12.8 CPU s, pass 1 31 s, windows 11 s per 10 000-grain sample at I = 5e-5, Verlet
# c = 0.3), scaled with the grain count and the number of steps; pipe-check: nothing
# (a variant's name is checked when make reads it).
.PHONY: pipe-value pipe-cost pipe-check
pipe-check: ;
pipe-value:
	@echo '$(strip $(if $(filter inertial,$(PARAM)),$(P_I),$(if $(filter window,$(PARAM)),$(P_SMALL_W),$(if $(filter rattlers,$(PARAM)),$(P_RATTLERS),$(if $(filter nsamp,$(PARAM)),$(P_NSAMP),$(if $(filter n,$(PARAM)),$(P_N),$(if $(filter integrator,$(PARAM)),$(or $(P_INTEGRATOR),gear)-$(or $(P_DT),0.1),$(if $(filter mu,$(PARAM)),1,$(if $(filter kn-level,$(PARAM)),1000,$(if $(filter d-max,$(PARAM)),3,$(if $(filter damping,$(PARAM)),per-pair,none)))))))))))'
P_SUMMARY_WINS := $(sort $(foreach s,$(P_SAMPLES),$(addprefix $s/,$(P_DIV_WINS) $(P_SHEAR_WINS))) $(foreach s,$(P_FIG7_SAMPLES),$s/cs-w$(P_BIG_W)))
pipe-cost:
	@awk -v scale='$(SCALE)' -v n=$(P_N) -v i=$(P_I) -v eps=$(P_EPS) -v c='$(or $(P_DT),0.1)' -v integ='$(or $(P_INTEGRATOR),gear)' \
	    -v prep='$(P_PREP)' -v nsamp=$(P_NSAMP) \
	    -v ms=$(words $(filter-out $(wildcard $(P_SAMPLES:%=$(P_SAMPLE_DIR)/%.gran)),$(P_SAMPLES:%=$(P_SAMPLE_DIR)/%.gran))) \
	    -v mr=$(words $(filter-out $(wildcard $(P_CURVES)),$(P_CURVES))) \
	    -v mw=$(words $(filter-out $(wildcard $(P_SUMMARY_WINS:%=$(P_O)/win/%.tri)),$(P_SUMMARY_WINS:%=$(P_O)/win/%.tri))) \
	    -v nw=$(words $(P_SUMMARY_WINS)) 'BEGIN { \
	    size = n / 1e4; steps = (5e-5 / i) * (0.3 / c) * (integ == "gear" ? 0.85 : 1); \
	    p = ms * 12.8 * size * (prep ~ /fire/ ? 1 : 10); r = mr * 31 * size * steps * eps / 0.015; \
	    w = (nw ? mw / nw : 0) * nsamp * 11 * size * steps; \
	    printf "%s: estimated %.0f CPU min (preparation %.0f, pass 1 %.0f, windows %.0f; %d of %d samples, %d of %d runs, %d of %d windows to do)\n", \
	        scale, (p + r + w) / 60, p / 60, r / 60, w / 60, ms, nsamp, mr, nsamp, mw, nw }'
