# Issue 26's observables, as generic rules over the study keys (read by
# pipelines/figures.mk, which includes this file at its end; the Makefile's wildcard
# include of pipelines/*.mk reads it before or after that and skips it then).
#
#   the critical stage   the divergence stage of the smallest D of P_DIV_DELTAS (D = 0,
#                        eps_cv itself, in the shipped studies): rho_v there as a power
#                        law over the full range of L (gran-slope, bootstrap over samples)
#   the null's collapse  the reshuffled means collapsed exactly as the measured ones
#   the fluctuation      gran-cg --subtract-mean per divergence window (fcg/), means, the
#                        collapse with the raw divergence collapse's options, fig-fluct
#   the correlation      gran-corr over each divergence stage's triangle tables, xi per
#                        stage (corr/), fig-corr
#   the plateau          gran-crossover over the raw divergence means (div/crossover.txt),
#                        fig-plateau
#   the band crossover   gran-crossover of each window-size curve from P_BAND_MIN_W on,
#                        over the ensemble, at eps_cs and at the band stages (band/),
#                        both definitions of the crossover
#   successive windows   P_SUCCESSIVE windows in a row per divergence stage from one resume
#                        (pipelines/windows.sh), gran-mean --windows, their spread
#   the summary rows     pipelines/summary_observables.sh (docs/figures.md lists the keys)
ifdef P_FIGURES_READ
ifndef P_OBSERVABLES_READ
P_OBSERVABLES_READ := 1

# The critical stage: the divergence stage nearest eps_cv (also the null test's).
P_CRIT_D := $(firstword $(sort $(P_DIV_DELTAS)))
P_CRIT_WIN := d$(P_CRIT_D)-w$(P_SMALL_W)
p_onset = $(if $(P_ONSET_FRACTION),--onset-fraction $(P_ONSET_FRACTION))

# --- per window: the fluctuation field and the raw field with both fields ----------
# fcg/: gran-cg --subtract-mean (the gradient minus its area-weighted mean; no level 0),
# cgall/: the raw field with both fields (fig-fluct draws div and shear side by side;
# cg/ of a divergence window holds div only).
define p_fwindow
$(P_O)/fcg/$1/$2.txt: $(call p_deps,$(P_O)/win/$1/$2.tri) | $(call P_T,cg)
	@mkdir -p $$(@D)
	$(BIN)/gran-cg --levels $(call p_levels,$1) --subtract-mean $$< -o $$@
$(P_O)/cgall/$1/$2.txt: $(call p_deps,$(P_O)/win/$1/$2.tri) | $(call P_T,cg)
	@mkdir -p $$(@D)
	$(BIN)/gran-cg --levels $(call p_levels,$1) $$< -o $$@
endef
$(foreach s,$(P_SAMPLES),$(foreach w,$(P_DIV_WINS),$(eval $(call p_fwindow,$s,$w))))
$(foreach k,fcg cgall,$(foreach w,$(P_DIV_WINS),$(eval $(call p_mean,$k,$w,$(P_SAMPLES)))))
P_FLUCT_MEANS := $(call p_means,fcg,$(P_DIV_WINS))
P_CGALL_MEANS := $(call p_means,cgall,$(P_DIV_WINS))
P_NULL_DIV_MEANS := $(call p_means,null,$(P_DIV_WINS))

# --- rho_v at the critical stage: the slope over the full range of L ---------------
$(P_O)/obs/slope-critical.txt: $(call p_deps,$(P_O)/mean/cg/$(P_CRIT_WIN).txt $(P_O)/mean/cg/$(P_CRIT_WIN).samples) | $(call P_T,slope)
	@mkdir -p $(@D)
	$(BIN)/gran-slope --y div $< $(call p_boot,$(P_O)/mean/cg/$(P_CRIT_WIN).samples) -q -o $@
$(P_O)/obs/fluct-slope-critical.txt: $(call p_deps,$(P_O)/mean/fcg/$(P_CRIT_WIN).txt $(P_O)/mean/fcg/$(P_CRIT_WIN).samples) | $(call P_T,slope)
	@mkdir -p $(@D)
	$(BIN)/gran-slope --y div $< $(call p_boot,$(P_O)/mean/fcg/$(P_CRIT_WIN).samples) -q -o $@

# The fluctuation field's power law at every divergence stage, over the middle scales
# (pipelines/fluct_slopes.sh: from 1.5 D_max to a quarter of the cell), fig-fluct (c).
P_FLUCT_SLOPES := $(P_O)/obs/fluct-slopes.txt
$(P_FLUCT_SLOPES): $(call p_deps,$(foreach w,$(P_DIV_WINS),$(P_O)/mean/fcg/$w.txt $(P_O)/mean/fcg/$w.samples) $(P_O)/dmax.txt) pipelines/fluct_slopes.sh | $(call P_T,slope)
	@mkdir -p $(@D)
	bash pipelines/fluct_slopes.sh $(BIN) $(P_O) $(P_O)/dmax.txt $(if $(call p_boot,x),$(P_BOOT),0) "$(P_DIV_WINS)" > $@.tmp && mv $@.tmp $@

# --- collapses beside the divergence one, with its options -------------------------
# $(call p_divlike,DIR,MEANS): DIR/long.txt, DIR/samples.txt and DIR/collapse.txt,
# DIR/collapsed.txt exactly as div/ (--y div --ec eps_cv, the same bootstrap, the
# stages at D <= 0 left out by name: gran-collapse refuses a curve at eps1 >= ec; the
# pipeline test checks ncurves).
define p_divlike
$(P_O)/$1/long.txt $(P_O)/$1/samples.txt &: $(call p_deps,$2)
	@mkdir -p $$(@D)
	cat $$(P_IN) > $(P_O)/$1/long.txt.tmp && cat $$(P_IN:.txt=.samples) > $(P_O)/$1/samples.txt
	mv $(P_O)/$1/long.txt.tmp $(P_O)/$1/long.txt
$(P_O)/$1/collapse.txt $(P_O)/$1/collapsed.txt &: $(call p_deps,$(P_O)/$1/long.txt $(P_O)/stages/cv) | $(call P_T,collapse)
	$$(LAUNCH) $(BIN)/gran-collapse $$< --y div --ec $$$$(cat $(P_O)/stages/cv) -q $(call p_boot,$(P_O)/$1/samples.txt) \
	    $(call p_nofit,$$$$) --collapsed $(P_O)/$1/collapsed.txt -o $(P_O)/$1/collapse.txt
endef
$(eval $(call p_divlike,divnull,$(P_NULL_DIV_MEANS)))
$(eval $(call p_divlike,fluct,$(P_FLUCT_MEANS)))

# --- the collapse over the method's stages alone ------------------------------------
# The raw and reshuffled divergence collapses again with the stages farther than
# P_METHOD_DELTA left out as well (the method's stages run from about Delta = 0.6 down;
# the far ones are kept in the main collapse as an option of the study): method/,
# methodnull/ (collapse.txt only). An empty P_METHOD_DELTA, no stage beyond it, or fewer
# than two stages within it: none.
P_METHOD_FAR := $(strip $(if $(P_METHOD_DELTA),$(foreach d,$(P_DIV_DELTAS),$(if $(shell awk 'BEGIN { exit !($d > $(P_METHOD_DELTA)) }' && echo y),d$d))))
# A collapse needs two curves: the stages with 0 < D <= P_METHOD_DELTA.
P_METHOD_NCURVES := $(words $(filter-out $(P_METHOD_FAR) $(P_DIV_NOFIT),$(P_DIV_STAGES)))
ifneq ($(and $(P_METHOD_FAR),$(filter-out 0 1,$(P_METHOD_NCURVES))),)
P_METHOD_EXCL := $(P_DIV_NOFIT:%=$(P_O)/stages/%) $(P_METHOD_FAR:%=$(P_O)/stages/%)
define p_method
$(P_O)/$1/collapse.txt: $(call p_deps,$(P_O)/$2/long.txt $(P_O)/$2/samples.txt $(P_O)/stages/cv $(P_METHOD_EXCL)) | $(call P_T,collapse)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-collapse $(P_O)/$2/long.txt --y div --ec $$$$(cat $(P_O)/stages/cv) -q $(call p_boot,$(P_O)/$2/samples.txt) \
	    --exclude-eps $$$$(cat $(P_METHOD_EXCL) | paste -sd, -) -o $$@
endef
$(eval $(call p_method,method,div))
$(eval $(call p_method,methodnull,divnull))
P_METHOD_SUMMARY := --method $(P_O)/method/collapse.txt --method-null $(P_O)/methodnull/collapse.txt --method-delta $(P_METHOD_DELTA)
endif

# --- the plateau against Delta: crossovers of the raw divergence curves -------------
$(P_O)/div/crossover.txt: $(call p_deps,$(P_O)/div/long.txt) | $(call P_T,crossover)
	$(BIN)/gran-crossover --y div --allow-none $(p_onset) $< -q -o $@

# --- the correlation length per divergence stage -----------------------------------
# corr/dD.txt: C(r) over the stage's samples (r in D_max), corr/dD.xi its xi row,
# tagged with eps1 and Delta; corr/xi.txt the stages joined (Delta decreasing).
define p_corr
$(P_O)/corr/$1.txt $(P_O)/corr/$1.xi &: $(call p_deps,$(foreach s,$(P_SAMPLES),$(P_O)/win/$s/$1-w$(P_SMALL_W).tri) $(P_O)/stages/$1 $(P_O)/dmax.txt) | $(call P_T,corr)
	@mkdir -p $$(@D)
	$$(LAUNCH) $(BIN)/gran-corr --length-unit $$$$(cat $(P_O)/dmax.txt) --tag eps1=$$$$(cat $(P_O)/stages/$1) --tag delta=$(1:d%=%) \
	    --summary $(P_O)/corr/$1.xi $(foreach s,$(P_SAMPLES),$(P_O)/win/$s/$1-w$(P_SMALL_W).tri) -q -o $(P_O)/corr/$1.txt
endef
$(foreach d,$(P_DIV_STAGES),$(eval $(call p_corr,$d)))
$(P_O)/corr/xi.txt: $(call p_deps,$(P_DIV_STAGES:%=$(P_O)/corr/%.xi))
	awk 'NR == FNR || !/^#/' $(P_IN) > $@.tmp && mv $@.tmp $@

# --- the band width the method's way: crossover of the window-size curves -----------
# At eps_cs and at each band stage (P_BAND_STAGES, 0.65 eps_peak in the shipped studies),
# every window of P_BAND_WINDOWS (figures.mk: P_FIG7_WINDOWS from P_BAND_MIN_W on) on
# every sample of the ensemble: the mean over samples (mean/band/, errors over samples)
# and one gran-crossover each (the curves of a stage share eps1, so they are fitted one
# at a time). No band windows: no band crossover (its rows none).
P_SUMMARY_WINS := $(sort $(P_SUMMARY_WINS) $(foreach s,$(P_SAMPLES),$(addprefix $s/,$(P_BAND_WINS))))
define p_bandx
$(P_O)/mean/band/$1.txt $(P_O)/mean/band/$1.samples &: $(call p_deps,$(foreach s,$(P_SAMPLES),$(P_O)/cg/$s/$1.txt) $(P_O)/stages/$(firstword $(subst -w, ,$1))) | $(call P_T,mean)
	@mkdir -p $$(@D)
	$(BIN)/gran-mean $(foreach s,$(P_SAMPLES),$(P_O)/cg/$s/$1.txt) --tag eps1=$$$$(cat $(P_O)/stages/$(firstword $(subst -w, ,$1))) \
	    --per-sample $(P_O)/mean/band/$1.samples -o $(P_O)/mean/band/$1.txt
$(P_O)/band/$1.txt: $(call p_deps,$(P_O)/mean/band/$1.txt) | $(call P_T,crossover)
	@mkdir -p $$(@D)
	$(BIN)/gran-crossover --y shear --allow-none $(p_onset) $$< -q -o $$@
endef
$(foreach w,$(P_BAND_WINS),$(eval $(call p_bandx,$w)))
P_BANDX := $(P_BAND_WINS:%=$(P_O)/band/%.txt)

# --- successive windows (P_SUCCESSIVE K > 1) -----------------------------------------
# Per sample and divergence stage, K windows of P_SMALL_W in a row from one resume
# (pipelines/windows.sh; window 1 is the stage's own window), their divergence tables
# (succ/), and per stage the mean over samples of each sample's K windows averaged
# (gran-mean --windows K: errors over samples) with the window-to-window spread
# (mean/succ/WIN.spread: X_wsd X_wrel X_wlag1 per level). At the critical stage,
# gran-slope of the window-averaged curve (succ_rho_v_critical).
P_SUCC_K := $(strip $(P_SUCCESSIVE))
$(if $(filter-out 1 2 3 4 5 6 7 8 9 10 11 12 13 14 15 16,$(P_SUCC_K)),$(error $(STUDY): P_SUCCESSIVE must be a whole number of windows from 1 to 16 (got '$(P_SUCCESSIVE)')))
P_SUCC_ON := $(filter-out 1,$(P_SUCC_K))
P_SUCC_KS := $(shell seq 1 $(P_SUCC_K))
define p_succ
$(foreach k,$(P_SUCC_KS),$(P_O)/succ/$1/$2-k$k.tri) &: $(call p_deps,$(P_O)/stages/$(firstword $(subst -w, ,$2)) $(P_RUN)/$1/curve.txt) $(P_RATTLER_FILE) | $(call P_T,biaxial diff grad)
	$$(LAUNCH) bash pipelines/windows.sh $(BIN) $(P_SAMPLE_DIR)/$1.gran $(P_RUN)/$1/ckpt $(P_O)/stages/$(firstword $(subst -w, ,$2)) $(P_SMALL_W) $(P_SUCC_K) \
	    $(P_O)/succ/$1/$2 $(P_THREADS) "$(P_GRAD_OPTS)" $(P_DEM)
$(foreach k,$(P_SUCC_KS),$(eval $(call p_succ_cg,$1,$2-k$k)))
endef
define p_succ_cg
$(P_O)/succ/$1/$2.txt: $(call p_deps,$(P_O)/succ/$1/$2.tri) | $(call P_T,cg)
	$(BIN)/gran-cg --fields div --levels $(call p_levels,$1) $$< -o $$@
endef
define p_succ_mean
$(P_O)/mean/succ/$1.txt $(P_O)/mean/succ/$1.samples $(P_O)/mean/succ/$1.spread &: $(call p_deps,$(foreach s,$(P_SAMPLES),$(foreach k,$(P_SUCC_KS),$(P_O)/succ/$s/$1-k$k.txt)) $(P_O)/stages/$(firstword $(subst -w, ,$1))) | $(call P_T,mean)
	@mkdir -p $$(@D)
	$(BIN)/gran-mean $(foreach s,$(P_SAMPLES),$(foreach k,$(P_SUCC_KS),$(P_O)/succ/$s/$1-k$k.txt)) --windows $(P_SUCC_K) \
	    --window-spread $(P_O)/mean/succ/$1.spread --tag eps1=$$$$(cat $(P_O)/stages/$(firstword $(subst -w, ,$1))) \
	    --per-sample $(P_O)/mean/succ/$1.samples -o $(P_O)/mean/succ/$1.txt
endef
ifneq ($(P_SUCC_ON),)
$(foreach s,$(P_SAMPLES),$(foreach w,$(P_DIV_WINS),$(eval $(call p_succ,$s,$w))))
$(foreach w,$(P_DIV_WINS),$(eval $(call p_succ_mean,$w)))
$(P_O)/obs/succ-slope-critical.txt: $(call p_deps,$(P_O)/mean/succ/$(P_CRIT_WIN).txt $(P_O)/mean/succ/$(P_CRIT_WIN).samples) | $(call P_T,slope)
	@mkdir -p $(@D)
	$(BIN)/gran-slope --y div $< $(call p_boot,$(P_O)/mean/succ/$(P_CRIT_WIN).samples) -q -o $@
# make pipe-cost counts each resume as one window (the K - 1 further windows of
# P_SMALL_W each left out: under 10 % at the paper scale's checkpoint spacing).
P_SUCC_TRI1 := $(foreach s,$(P_SAMPLES),$(P_DIV_WINS:%=$(P_O)/succ/$s/%-k1.tri))
P_SUCC_SUMMARY := --succ $(P_O)/obs/succ-slope-critical.txt --succ-spread $(P_O)/mean/succ/$(P_CRIT_WIN).spread
.PHONY: pipe-successive
pipe-successive: $(P_DIV_WINS:%=$(P_O)/mean/succ/%.spread)
figures summary: $(P_DIV_WINS:%=$(P_O)/mean/succ/%.spread)
endif

# --- the figures ------------------------------------------------------------------
P_OBS_FIGS := fig-fluct fig-corr fig-plateau
.PHONY: $(P_OBS_FIGS)
$(foreach f,$(P_OBS_FIGS),$(eval $f: $(P_F)/$f.png $(P_F)/$f.pdf))
figures: $(P_OBS_FIGS)
$(P_OBS_FIGS): $(P_STAGES_MK)

P_FLUCT_IN := $(P_CGALL_MEANS) $(P_FLUCT_MEANS) $(P_O)/dmax.txt $(P_FLUCT_SLOPES)
$(P_F)/fig-fluct.png $(P_F)/fig-fluct.pdf &: $(call p_deps,$(P_FLUCT_IN)) pipelines/fig-fluct.gp pipelines/common.gp
	bash $(P_GP) fig-fluct $(P_O) $(P_F) "$(P_DIV_WINS)"
P_CORR_IN := $(P_DIV_STAGES:%=$(P_O)/corr/%.txt) $(P_O)/corr/xi.txt
$(P_F)/fig-corr.png $(P_F)/fig-corr.pdf &: $(call p_deps,$(P_CORR_IN)) pipelines/fig-corr.gp pipelines/common.gp
	bash $(P_GP) fig-corr $(P_O) $(P_F) "$(P_DIV_STAGES)"
P_PLATEAU_IN := $(P_O)/div/crossover.txt $(P_O)/div/long.txt $(P_O)/stages/cv
$(P_F)/fig-plateau.png $(P_F)/fig-plateau.pdf &: $(call p_deps,$(P_PLATEAU_IN)) pipelines/fig-plateau.gp pipelines/common.gp
	bash $(P_GP) fig-plateau $(P_O) $(P_F)

# --- the summary rows (appended to summary.txt by the summary rule) -----------------
P_OBS_IN := --dmax $(P_O)/dmax.txt --slope $(P_O)/obs/slope-critical.txt --div $(P_O)/div/collapse.txt \
    --null $(P_O)/divnull/collapse.txt --fluct $(P_O)/fluct/collapse.txt \
    --fluct-slope $(P_O)/obs/fluct-slope-critical.txt --fluct-slopes $(P_FLUCT_SLOPES) --xi $(P_O)/corr/$(P_CRIT_D:%=d%).xi \
    $(foreach f,$(P_BANDX),--band $f) $(P_SUCC_SUMMARY) $(P_METHOD_SUMMARY)
P_OBS_FILES := $(filter-out --% $(P_METHOD_DELTA),$(P_OBS_IN))
$(P_F)/summary.txt: $(call p_deps,$(P_OBS_FILES)) pipelines/summary_observables.sh

endif
endif
