# The study on a Slurm cluster (issue 14). Two routes, both documented in the README
# ("On a cluster"):
#   make figures SCALE=... LAUNCH='srun -n1 -c1 --exclusive'   from an allocation
#   scripts/slurm-study.sh SCALE [OPTION]...                   job arrays, no make kept alive
#   make deps-slurm    Debian's slurmctld, slurmd, slurm-client and munge (for the test)
#   make test-slurm    both routes at SCALE=tiny through a private single-node Slurm
.PHONY: deps-slurm test-slurm pipe-slurm-plan

deps-slurm:
	@bash scripts/deps.sh --slurm

# Part of `make test`, but not of its SAN=1 pass: the sanitizer build would only run
# the same tiny study again, several times slower, through the same shell scripts.
test-slurm: tools
	bash tests/slurm_test.sh $(BIN)
ifneq ($(SAN),1)
test: test-slurm
endif

# What scripts/slurm-study.sh submits: the study's job list, written by make from
# pipelines/figures.mk's own lists (named pipe-... so an unknown study is refused
# there); the script reads it and parses nothing of make's. One "KEY VALUE..." line each:
#   out DIR, fig DIR, threads T   the study's folders and threads per DEM job
#   pass1 TARGET N todo        a pass-1 curve of N grains (the sample is prepared by the same
#                              job); todo: 1 when it does not exist yet, else 0
#   window TARGET N todo       a window's triangle table that does not wait for the shear fit
#   cswindow TARGET N todo     a window at eps_cs (made by the final job)
#   shared TARGET...           what every window needs first (the stages), made under a lock
#   goal TARGET...             what the final job makes (figures; single-sample studies: the
#                              windows and the figures that need no ensemble)
#   after JOB JOB...           the dependencies: windows after pass1, final after both
#   cost succ N SECONDS        the same for a group of P_SUCCESSIVE windows of P_SMALL_W
#                              from one resume (a window line whose target ends in -k1.tri)
#   cost pass1|window N SECONDS  the longest CPU time of one such job of N grains, from the
#                              C++ cost model (gran-prepare --plan, gran-biaxial --plan at the
#                              slowest one-thread rate of bench/results/md.txt; a window re-runs
#                              at most the kept-checkpoint interval, then its width)
# A target that exists but is out of date (a moved stage's window) is remade by the
# final job's make, which makes everything its goal needs.
SLURM_GOAL ?= $(if $(filter 1,$(P_NSAMP)),pipe-windows fig1 fig2 fig3 fig4 fig-null,figures)
SLURM_PASS1 = $(P_CURVES) $(if $(P_BIG_N),$(P_RUN)/big/curve.txt)
# The successive windows (P_SUCCESSIVE > 1) as window jobs too: the first of each group of K,
# whose rule makes all K from one resume.
SLURM_WINDOWS = $(foreach t,$(P_PASS2),$(P_O)/win/$t.tri) $(P_SUCC_TRI1)
SLURM_CS_WINDOWS = $(foreach t,$(filter-out $(P_PASS2),$(P_WIN_SET)),$(P_O)/win/$t.tri)
slurm_n = $(if $(findstring /big/,$1),$(P_BIG_N),$(P_N))
slurm_line = printf '%s %s %s %s\n' $1 $2 $(call slurm_n,$2) $(if $(wildcard $2),0,1);
SLURM_RATE = $(shell awk '/^\#/ { if ($$2 == "N") for (i = 2; i <= NF; i++) c[$$i] = i - 1; next } \
    NF && $$c["threads"] == 1 && (m == "" || $$c["cpu_particle_steps_per_s"] < m) { m = $$c["cpu_particle_steps_per_s"] } \
    END { print m }' bench/results/md.txt 2> /dev/null)
SLURM_WSTRAIN = $(shell awk 'BEGIN { print $(or $(P_KEEP_EVERY),$(P_CKPT_EVERY)) + 1.02 * $1 + 2e-5 }')
slurm_plan = $(BIN)/gran-biaxial --plan --plan-grains $1 $(if $(P_D_MAX),--plan-d-max $(P_D_MAX)) \
    $(if $(SLURM_RATE),--plan-rate $(SLURM_RATE)) $(strip $(P_DEM)) --until $2 | awk '$$1 == "cpu_s" { print $$2 }'
slurm_prep = $(BIN)/gran-prepare -n $1 $(strip $(P_PREP_OPTS)) --plan | awk '$$1 == "cpu_s" { print $$2 }'
pipe-slurm-plan: | $(call P_T,prepare biaxial)
	@printf 'out %s\nfig %s\nthreads %s\n' '$(P_O)' '$(P_F)' '$(P_THREADS)'
	@$(foreach t,$(SLURM_PASS1),$(call slurm_line,pass1,$t))
	@$(foreach t,$(SLURM_WINDOWS),$(call slurm_line,window,$t))
	@$(foreach t,$(SLURM_CS_WINDOWS),$(call slurm_line,cswindow,$t))
	@printf 'shared %s\n' '$(strip $(P_RATTLER_FILE) $(P_STAGES_MK) $(P_STAGE_FILES))'
	@printf 'goal %s\n' '$(SLURM_GOAL)'
	@printf 'after %s\n' 'windows pass1' 'final pass1 windows'
	@$(foreach n,$(P_N) $(P_BIG_N),echo "cost pass1 $n $$(awk -v a=$$($(call slurm_prep,$n)) -v b=$$($(call slurm_plan,$n,$(P_EPS))) 'BEGIN { print a + b }')";)
	@$(foreach n,$(P_N) $(P_BIG_N),$(foreach w,$(sort $(P_SMALL_W) $(P_BIG_W) $(P_FIG7_WINDOWS)),echo "cost window $n $w $$($(call slurm_plan,$n,$(call SLURM_WSTRAIN,$w)))";))
	@$(if $(P_SUCC_ON),echo "cost succ $(P_N) $$($(call slurm_plan,$(P_N),$(call SLURM_WSTRAIN,$(shell awk 'BEGIN { print $(P_SUCC_K) * $(P_SMALL_W) }'))))")
