# make test: build everything and run the whole suite (unit and smoke tests) via CTest.
.PHONY: test
test: deps build
	cd $(BUILD) && ctest --output-on-failure --timeout 1200 -j 2

# make test-fast: the unit tests and the workflow's pure-Python tests, for the
# edit-compile loop; no LIGGGHTS run (about a minute).
.PHONY: test-fast
test-fast: deps build
	cd $(BUILD) && ctest --output-on-failure -j 2 -E '^smoke\.'
