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

# What scripts/slurm-study.sh submits, read from pipelines/figures.mk's own lists
# (named pipe-... so an unknown SCALE is refused there). One "KEY VALUE..." line each:
#   pass1 TARGET       a pass-1 curve (the sample is prepared by the same job)
#   window TARGET      a window's triangle table that does not wait for the shear fit
#   shared TARGET      what every window needs first (the stages), made under a lock
#   goal TARGET...     what the final job makes (figures; single-sample scales: the
#                      windows and the figures that need no ensemble)
#   var NAME VALUE     the scale's parameters, for the time estimate
SLURM_GOAL ?= $(if $(filter 1,$(P_NSAMP)),pipe-windows fig1 fig2 fig3 fig4 fig-null,figures)
SLURM_PASS1 = $(P_CURVES) $(if $(P_BIG_N),$(P_RUN)/big/curve.txt)
SLURM_WINDOWS = $(foreach t,$(P_PASS2),$(P_O)/win/$t.tri)
SLURM_CS_WINDOWS = $(foreach t,$(filter-out $(P_PASS2),$(P_WIN_SET)),$(P_O)/win/$t.tri)
SLURM_VARS := P_NSAMP P_N P_BIG_N P_EPS P_I P_INTEGRATOR P_DT P_CKPT_EVERY P_KEEP_UNTIL P_KEEP_EVERY \
    P_SMALL_W P_BIG_W P_FIG7_WINDOWS P_PREP P_THREADS BIN
pipe-slurm-plan:
	@printf 'out %s\n' '$(P_O)'
	@printf 'fig %s\n' '$(P_F)'
	@printf 'pass1 %s\n' $(SLURM_PASS1)
	@printf 'window %s\n' $(SLURM_WINDOWS)
	@printf 'cswindow %s\n' $(SLURM_CS_WINDOWS)
	@printf 'shared %s\n' $(P_RATTLER_FILE) $(P_O)/stages.stamp $(P_STAGE_FILES)
	@printf 'goal %s\n' '$(SLURM_GOAL)'
	@$(foreach v,$(SLURM_VARS),printf 'var %s %s\n' '$v' '$(strip $($v))';)
