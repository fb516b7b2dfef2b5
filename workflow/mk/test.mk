# make test: build everything and run the whole suite (unit and smoke tests) via CTest.
.PHONY: test
test: deps build
	cd $(BUILD) && ctest --output-on-failure --timeout 1200 -j 2
