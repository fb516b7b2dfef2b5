# chutepost (postproc/) and the unit tests, through CMake.
BUILD     ?= build
CHUTEPOST  = $(BUILD)/postproc/chutepost
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release

.PHONY: build
build: deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null
	@cmake --build $(BUILD) -j 2
