# chutepost (postproc/) and the unit tests, through CMake. The binary is a file target:
# rebuilt when a source changes, not otherwise.
BUILD       ?= build
CHUTEPOST    = $(BUILD)/postproc/chutepost
CMAKE_FLAGS ?= -DCMAKE_BUILD_TYPE=Release
POSTPROC_SOURCES := $(shell find postproc tests/unit -name '*.cpp' -o -name '*.hpp') \
                    CMakeLists.txt postproc/CMakeLists.txt tests/CMakeLists.txt

$(BUILD)/CMakeCache.txt: | deps
	@cmake -S . -B $(BUILD) $(CMAKE_FLAGS) >/dev/null

$(CHUTEPOST): $(POSTPROC_SOURCES) | $(BUILD)/CMakeCache.txt
	@cmake --build $(BUILD) -j 2

.PHONY: build
build: deps $(BUILD)/CMakeCache.txt
	@cmake --build $(BUILD) -j 2
