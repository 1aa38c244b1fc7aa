# paper1: one paper-scale sample through both passes, timing the study on a machine
# (make SCALE=paper1 pipe-windows fig1 fig2 fig3 fig4 fig-null: the collapse fits need
# an ensemble). Figures: $(FIG_ROOT)/paper1.
include studies/paper.mk
P_NSAMP := 1              # one sample
P_BIG_N :=                # no large sample: s01 plays its part
P_BIG_MAP_LEVEL := 5      # so its maps are at the ensemble's level
