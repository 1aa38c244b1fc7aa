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
PIPE_OUT ?= out/$(SCALE)
PIPE_FIG ?= figures/$(SCALE)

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
#   P_KEEP_UNTIL P_KEEP_EVERY  pass 1 keeps checkpoints every P_KEEP_EVERY up to eps1 =
#                        P_KEEP_UNTIL (where the stages lie), then every P_CKPT_EVERY:
#                        a window then re-runs at most P_KEEP_EVERY of strain
#   P_INTEGRATOR P_DT    integrator and time-step factor of the biaxial runs
#                        (empty: gran-biaxial's defaults)
#   P_PREP               extra gran-prepare options
#   P_SAMPLE_DIR         where the prepared samples go (scales may share them)
ifneq ($(filter $(SCALE),paper paper1),)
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
P_N := 10000
P_MAP_LEVEL := 5
P_THREADS := 1
ifeq ($(SCALE),paper)
P_NSAMP := 50
P_BIG_N := 45000
P_BIG_MAP_LEVEL := 6
else
# paper1: one paper-scale sample through both passes (timing the study on a machine).
P_NSAMP := 1
P_BIG_MAP_LEVEL := 5
endif
else ifeq ($(SCALE),tiny)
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
else ifeq ($(SCALE),quick)
P_NSAMP := 4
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
else ifneq ($(filter acc-%,$(SCALE)),)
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
P_INTEGRATOR := $(word 2,$(subst -, ,$(SCALE)))
P_DT := $(word 3,$(subst -, ,$(SCALE)))
P_SAMPLE_DIR := out/acc-samples
P_PREP := --method md
PIPE_FIG := out/$(SCALE)/figures
else ifneq ($(filter fig% figures pipe-%,$(MAKECMDGOALS)),)
$(error SCALE must be quick, paper, paper1, tiny or acc-INTEGRATOR-C (got '$(SCALE)'))
endif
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
P_FIG3_SAMPLE := data_samples/pipe/fig3-2500.gran

P_O := $(PIPE_OUT)
P_F := $(PIPE_FIG)
P_SAMPLES := $(shell seq -f 's%02g' 1 $(P_NSAMP))
P_MAP_SAMPLE := s01
P_BIG := $(if $(P_BIG_N),big,s01)
P_FIG7_SAMPLES := $(if $(P_BIG_N),big,$(P_SAMPLES))
P_SAMPLE_DIR ?= $(P_O)/samples
P_DEM := --inertial $(P_I) $(if $(P_INTEGRATOR),--integrator $(P_INTEGRATOR)) $(if $(P_DT),--dt-factor $(P_DT))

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
P_CURVES := $(P_SAMPLES:%=$(P_O)/run/%/curve.txt)

# --- pass 1: samples and curves ----------------------------------------------
# $(call p_sample,NAME,N,SEED)
define p_sample
$(P_SAMPLE_DIR)/$1.gran: | $(call P_T,prepare)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-prepare -n $2 --seed $3 $(P_PREP) -o $$@ -q
$(P_SAMPLE_DIR)/$1.info: $(call p_deps,$(P_SAMPLE_DIR)/$1.gran) | $(call P_T,convert)
	$(BIN)/gran-convert --info $$< -o $$@
$(P_O)/run/$1/curve.txt: $(call p_deps,$(P_SAMPLE_DIR)/$1.gran) | $(call P_T,biaxial)
	rm -rf $(P_O)/run/$1 && mkdir -p $(P_O)/run/$1/ckpt
	$$(LAUNCH) bash pipelines/pass1.sh $(BIN) $$< $(P_O)/run/$1 $(P_EPS) $(P_CURVE_EVERY) $(P_CKPT_EVERY) \
	    "$(P_KEEP_UNTIL)" "$(P_KEEP_EVERY)" $(P_THREADS) $(P_DEM)
endef
$(foreach s,$(P_SAMPLES),$(eval $(call p_sample,$s,$(P_N),$(shell echo $$(( $(P_SEED0) + 10#$(s:s%=%) ))))))
$(if $(P_BIG_N),$(eval $(call p_sample,big,$(P_BIG_N),$(P_BIG_SEED))))

# The ensemble's mean curve and its maxima (eps_cv, eps_peak), then the stages.
$(P_O)/curves/mean.txt $(P_O)/curves/peaks.txt &: $(call p_deps,$(P_CURVES)) pipelines/ensemble_curve.awk
	@mkdir -p $(@D)
	awk -v de=$(P_CURVE_EVERY) -v smooth=$(P_SMOOTH) -v mean=$(P_O)/curves/mean.txt.tmp \
	    -f pipelines/ensemble_curve.awk $(P_CURVES) > $(P_O)/curves/peaks.txt.tmp
	mv $(P_O)/curves/mean.txt.tmp $(P_O)/curves/mean.txt && mv $(P_O)/curves/peaks.txt.tmp $(P_O)/curves/peaks.txt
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
# $(call p_window,SAMPLE,STAGE,W): the triangle table of one window, then its
# coarse-grained table, its null-test table, and a map at level $4 (MAP-kK.txt).
define p_window
$(P_O)/win/$1/$2-w$3.tri: $(call p_deps,$(P_O)/stages/$2 $(P_O)/run/$1/curve.txt) | $(P_O)/stages.stamp $(call P_T,biaxial diff grad)
	$$(LAUNCH) bash pipelines/window.sh $(BIN) $(P_SAMPLE_DIR)/$1.gran $(P_O)/run/$1/ckpt $(P_O)/stages/$2 $3 $$@ $(P_THREADS) $(P_DEM)
$(P_O)/cg/$1/$2-w$3.txt: $(call p_deps,$(P_O)/win/$1/$2-w$3.tri) | $(call P_T,cg)
	@mkdir -p $$(@D)
	$(BIN)/gran-cg --fields $(call p_fields,$2) $$< -o $$@
$(P_O)/null/$1/$2-w$3.txt: $(call p_deps,$(P_O)/win/$1/$2-w$3.tri) | $(call P_T,cg)
	@mkdir -p $$(@D)
	$(BIN)/gran-cg --fields $(call p_fields,$2) --shuffle $(P_SHUFFLE_SEED) $$< -o $$@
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

# Ensemble means of one window over samples, tagged with the stage's eps1.
# $(call p_mean,KIND,WIN,SAMPLES) with KIND cg or null. A single sample (the
# 45 000-grain one of fig7, the paper1 scale) has no ensemble error: its table is
# only reshaped (errors 0), which plots but cannot weight a collapse fit.
define p_mean
$(P_O)/mean/$1/$2.txt: $(call p_deps,$(foreach s,$3,$(P_O)/$1/$s/$2.txt) $(P_O)/stages/$(firstword $(subst -w, ,$2))) | $(call P_T,mean)
	@mkdir -p $$(@D)
	$(if $(word 2,$3),$(BIN)/gran-mean $(foreach s,$3,$(P_O)/$1/$s/$2.txt) --tag eps1=$$$$(cat $(P_O)/stages/$(firstword $(subst -w, ,$2))) -o $$@,\
	awk -v tag=eps1=$$$$(cat $(P_O)/stages/$(firstword $(subst -w, ,$2))) -f pipelines/one_mean.awk $(P_O)/$1/$3/$2.txt > $$@.tmp && mv $$@.tmp $$@)
endef
$(foreach k,cg null,$(foreach w,$(P_DIV_WINS) $(P_SHEAR_WINS),$(eval $(call p_mean,$k,$w,$(P_SAMPLES)))))
$(foreach w,$(P_FIG7_WINS),$(eval $(call p_mean,cg,$w,$(P_FIG7_SAMPLES))))
p_means = $(foreach w,$2,$(P_O)/mean/$1/$w.txt)

# The prepared samples alone (the accuracy benchmark shares them between scales).
.PHONY: acc-samples
acc-samples: $(P_SAMPLES:%=$(P_SAMPLE_DIR)/%.gran)

# Every window that does not wait for the shear fit, with its tables and maps, and
# the curves: one sample through both passes (make SCALE=paper1 pipe-windows).
.PHONY: pipe-windows
P_PASS2 := $(foreach t,$(P_WIN_SET),$(if $(findstring /cs-w,$t),,$t))
pipe-windows: $(P_CURVES) $(foreach t,$(P_PASS2),$(P_O)/cg/$t.txt $(P_O)/null/$t.txt)

# --- scaling analysis ----------------------------------------------------------
P_DIV_MEANS := $(call p_means,cg,$(P_DIV_WINS))
P_SHEAR_MEANS := $(call p_means,cg,$(P_SHEAR_WINS))
$(P_O)/div/long.txt: $(call p_deps,$(P_DIV_MEANS))
	@mkdir -p $(@D)
	cat $(P_IN) > $@.tmp && mv $@.tmp $@
$(P_O)/shear/long.txt: $(call p_deps,$(P_SHEAR_MEANS))
	@mkdir -p $(@D)
	cat $(P_IN) > $@.tmp && mv $@.tmp $@
$(P_O)/div/collapse.txt $(P_O)/div/collapsed.txt &: $(call p_deps,$(P_O)/div/long.txt $(P_O)/stages/cv) | $(call P_T,collapse)
	$(LAUNCH) $(BIN)/gran-collapse $< --y div --ec $$(cat $(P_O)/stages/cv) -q \
	    --collapsed $(P_O)/div/collapsed.txt > $(P_O)/div/collapse.txt.tmp
	mv $(P_O)/div/collapse.txt.tmp $(P_O)/div/collapse.txt
$(P_O)/shear/crossover.txt: $(call p_deps,$(P_SHEAR_MEANS)) pipelines/crossover.sh | $(call P_T,crossover)
	@mkdir -p $(@D)
	bash pipelines/crossover.sh $(BIN) shear $(P_SHEAR_MEANS) > $@.tmp && mv $@.tmp $@
$(P_O)/shear/saturation.txt: $(call p_deps,$(P_O)/shear/crossover.txt) pipelines/saturation.awk
	awk -f pipelines/saturation.awk $< > $@.tmp && mv $@.tmp $@
$(P_O)/shear/collapse.txt $(P_O)/shear/collapsed.txt &: $(call p_deps,$(P_O)/shear/long.txt $(P_O)/shear/saturation.txt) | $(call P_T,collapse)
	$(LAUNCH) $(BIN)/gran-collapse $< --y shear --fit-ec \
	    --max-eps $$(awk '$$1 == "max_eps" { print $$2 }' $(P_O)/shear/saturation.txt) \
	    --collapsed $(P_O)/shear/collapsed.txt -q > $(P_O)/shear/collapse.txt.tmp
	mv $(P_O)/shear/collapse.txt.tmp $(P_O)/shear/collapse.txt
# eps_cs is a stage too (the shear map, the window-size study), set by the fit.
$(P_O)/stages-cs.stamp: $(call p_deps,$(P_O)/shear/collapse.txt)
	bash pipelines/stage_cs.sh $(P_O)/stages $<
	touch $@
$(P_O)/stages/cs: | $(P_O)/stages-cs.stamp
	bash pipelines/stage_cs.sh $(P_O)/stages $(P_O)/shear/collapse.txt
$(P_O)/band.txt: $(call p_deps,$(foreach s,$(P_FIG7_SAMPLES),$(P_O)/map/$s/cs-w$(P_BIG_W)-k$(call p_band_level,$s).txt)) pipelines/band.awk
	for f in $(filter %.txt,$(P_IN)); do awk -v level=$(call p_band_level,$(firstword $(P_FIG7_SAMPLES))) -f pipelines/band.awk $$f; done > $@.tmp && mv $@.tmp $@

# --- figures -----------------------------------------------------------------
# Every figure: figures/SCALE/figN.png and a vector copy figN.pdf, from gnuplot.
P_GP = pipelines/plot.sh
P_FIGS := fig1 fig2 fig3 fig4 fig5 fig6 fig7 fig-null
.PHONY: figures $(P_FIGS)
$(foreach f,$(P_FIGS),$(eval $f: $(P_F)/$f.png $(P_F)/$f.pdf))
figures: $(P_FIGS) $(P_F)/summary.txt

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
$(P_O)/fig3/cg.txt: $(call p_deps,$(P_O)/fig3/disp.txt) | $(call P_T,grad cg)
	$(BIN)/gran-grad $< | $(BIN)/gran-cg - -o $@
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

P_NULL_IN := $(P_DIV_MEANS) $(call p_means,null,$(P_DIV_WINS)) $(P_SHEAR_MEANS) $(call p_means,null,$(P_SHEAR_WINS)) $(P_O)/dmax.txt
$(P_F)/fig-null.png $(P_F)/fig-null.pdf &: $(call p_deps,$(P_NULL_IN)) pipelines/fig-null.gp pipelines/common.gp pipelines/norm.awk
	bash $(P_GP) fig-null $(P_O) $(P_F) "$(P_DIV_STAGES)" "$(P_SHEAR_STAGES)" $(P_SMALL_W)

P_SUMMARY_IN := $(P_O)/curves/peaks.txt $(P_O)/div/collapse.txt $(P_O)/shear/collapse.txt \
    $(P_O)/shear/saturation.txt $(P_O)/band.txt $(P_O)/dmax.txt
$(P_F)/summary.txt: $(call p_deps,$(P_SUMMARY_IN)) pipelines/summary.sh
	@mkdir -p $(@D)
	bash pipelines/summary.sh $(P_SUMMARY_IN) > $@.tmp && mv $@.tmp $@
