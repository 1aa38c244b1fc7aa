# The paper study: 50 samples of 10 000 grains and one of 45 000 (make -j2 figures SCALE=paper).
# A study is data: KEY := value lines only (an `include` of a base study allowed), every
# physical and analysis choice by name. An empty value means the tool's own default.
# Output: $(OUT_ROOT)/paper (pass 1, windows, tables), figures: $(FIG_ROOT)/paper.
# Variants: a file that includes this one and overrides keys (docs/figures.md, "Studies").

# --- ensemble -------------------------------------------------------------------
P_NSAMP := 50             # samples s01..sNN
P_N := 10000              # grains per sample
P_SEED0 := 1000           # sample k is prepared with seed P_SEED0 + k
P_BIG_N := 45000          # the large sample of fig2 and fig7 (empty: s01 plays its part)
P_BIG_SEED := 4500        # its seed

# --- preparation (gran-prepare) ---------------------------------------------------
# FIRE: 10 times cheaper than damped dynamics (bench/results/prepare.txt); its
# packings are slightly looser (docs/dem.md), which the study states.
P_PREP_METHOD := fire     # md or fire
P_D_MAX :=                # size ratio D_max / D_min (empty: gran-prepare's, 3)
P_KN_LEVEL :=             # k_n / sigma3, preparation and loading (empty: the tools', 1000)

# --- loading (gran-biaxial) -------------------------------------------------------
P_I := 5e-5               # inertial number
P_MU :=                   # friction coefficient (empty: gran-biaxial's, 1)
P_DAMPING :=              # per-pair or rate (empty: gran-biaxial's, per-pair)
# Velocity Verlet at c = 0.3: 2.5 times less CPU than Gear at c = 0.1 for shifts
# within those of an equally accurate twin run (bench/results/accuracy-exponents.txt).
P_INTEGRATOR := verlet    # gear or verlet (empty: gran-biaxial's, gear)
P_DT := 0.3               # time-step factor c, dt = c sqrt(m_min / k_n) (empty: the integrator's)
P_EPS := 0.015            # pass 1 loads each sample to this eps1
P_CURVE_EVERY := 5e-5     # curve output interval in eps1 (also the binning of the mean curve)
P_CKPT_EVERY := 1e-3      # kept-checkpoint interval above P_KEEP_UNTIL
P_KEEP_UNTIL := 0.011     # up to this eps1 (where the stages lie) checkpoints are kept
P_KEEP_EVERY := 2.5e-4    #   every P_KEEP_EVERY: a window re-runs at most this much strain
P_THREADS := 1            # threads per DEM job (make -j runs jobs side by side)

# --- stages and windows -----------------------------------------------------------
P_SMOOTH := 1e-3          # half width (eps1) of the running mean that finds the maxima
P_DIV_DELTAS := 0.9 0.8 0.6 0.4 0.3 0.2 0.1 0.05 0    # divergence stages eps1 = eps_cv (1 - D); 0: eps_cv itself (the critical stage)
P_SHEAR_DELTAS := 0.9 0.8 0.6 0.4 0.3 0.2 0.1 0.05 0  # shear stages eps1 = eps_peak (1 - D)
P_SMALL_W := 5e-6         # the small strain window (every stage)
P_BIG_W := 2.4e-3         # the large window (fig2's three windows, the band at eps_cs)
P_FIG7_WINDOWS := 5e-6 1.7e-5 5.7e-5 2e-4 6.8e-4 2.4e-3  # the window-size study at eps_cs
P_FIG3_EPS := 5e-3        # fig3: one window on the shipped 2 500-grain sample, from eps1 =
P_FIG3_W := 1e-3          #   P_FIG3_EPS, of width P_FIG3_W

# --- analysis ---------------------------------------------------------------------
P_MAP_LEVEL := 5          # coarse-graining level of the ensemble maps (fig4, fig6); the band
                          # width is measured one level finer
P_BIG_MAP_LEVEL := 6      # level of the large sample's maps (fig2)
# The triangles that touch a rattler are left out: with them, their cage motion
# swamps the correlations (bench/results/systematics.txt).
P_RATTLERS := drop-triangles  # gran-grad --rattlers: keep, drop-triangles or drop-grains
P_RATTLER_MIN := 2        # gran-grad --rattler-min-contacts
P_NSHUFFLES := 8          # shuffles per window of the null test (gran-cg --shuffles)
P_SHUFFLE_SEED := 77      # their seed
P_BOOT := 200             # bootstrap replicates over samples (eps_cv, eps_peak, exponents)
P_BOOT_MIN := 5           # used from this many samples on (below: the curvature rule)
P_BAND_MIN_W := 5e-5       # band_crossover_over_Dmax: the crossovers of the P_FIG7_WINDOWS curves from this window on (empty: not measured)
P_BAND_DELTAS := 0.35       # band stages eps1 = eps_peak (1 - D) of the band crossover, beside eps_cs (0.35: 0.65 eps_peak, where the method looks; empty: eps_cs alone)
P_BAND_CELL := 1          # band maps (band_width_over_Dmax) at a fixed physical resolution: cell edge at least this many D_max, the finest dyadic level (empty: one level finer than the map level)
P_ONSET_FRACTION :=       # gran-crossover --onset-fraction, the plateau onset's band (empty: the tool's, 0.1)
P_SUCCESSIVE := 4           # successive windows of P_SMALL_W per divergence stage, from one resume (1: none; pipelines/windows.sh)
P_METHOD_DELTA := 0.6       # the collapses again over the stages Delta <= this alone (the method's stages; empty: no such collapse)

# --- where things go --------------------------------------------------------------
P_SAMPLE_DIR :=           # prepared samples, under OUT_ROOT (empty: NAME/samples)
P_RUN_DIR :=              # pass-1 runs, under OUT_ROOT (empty: NAME/run)
P_FIG_UNDER := figures    # figures: FIG_ROOT/NAME (figures) or OUT_ROOT/NAME/figures (out)
