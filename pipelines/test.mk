# The end-to-end pipeline test (SCALE=tiny, in a temporary folder; about half a
# minute): make pipe-test, and make pipe-test-update to rewrite its golden files.
.PHONY: pipe-test pipe-test-update
pipe-test: tools
	bash tests/pipeline_test.sh $(BIN)
pipe-test-update: tools
	bash tests/pipeline_test.sh $(BIN) --update
	git diff --stat -- data_samples/pipe/golden-tiny
