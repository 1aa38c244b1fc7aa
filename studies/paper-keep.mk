# paper-keep: the paper scale with the method's own rattler choice (the triangles that
# touch a rattler kept), beside the paper study's (left out): the paper-comparison
# column the method's configuration gives (issue 26). It shares the paper study's samples
# and pass-1 runs and makes its summary only (make -j2 summary SCALE=paper-keep):
# no large sample, no successive windows, no band crossover windows.
include studies/paper.mk
P_BIG_N :=                # no large sample: s01 plays its part (band maps on the ensemble)
P_BIG_MAP_LEVEL := 5      # s01's maps at the ensemble's level
P_RATTLERS := keep        # the method's choice
P_SUCCESSIVE := 1         # no successive windows
P_BAND_MIN_W :=           # no band crossover windows (the rattler choice is the question)
P_SAMPLE_DIR := paper/samples  # the paper study's samples and pass-1 runs
P_RUN_DIR := paper/run
