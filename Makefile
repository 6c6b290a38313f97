# sharprgb: `make demo` runs the main job end to end, `make test` the test suite.
# Both set themselves up on a fresh Debian machine: Debian packages (checked, installed when
# root), a virtual environment in .venv, and the pinned Python packages of pyproject.toml.

PYTHON ?= python3
VENV := .venv
BIN := $(VENV)/bin
STAMP := $(VENV)/.sharprgb-installed
DEBIAN_PACKAGES := python3-venv libegl1 libgl1 libgl1-mesa-dri libllvm19
OUT := out
export PYOPENGL_PLATFORM := egl

.PHONY: demo test artifacts bench lint setup debian-packages bpy-venvs clean

demo: setup
	$(BIN)/sharprgb validate --out $(OUT)/validation
	$(BIN)/sharprgb validate --backend mitsuba --resolution 64 --spp 128 \
	    --out $(OUT)/validation-gi
	@echo "path-traced table at demo quality (64², 256/128 spp): $(OUT)/validation-gi/table.md; final quality:"
	@echo "  $(BIN)/sharprgb validate --backend mitsuba --resolution 128 --quality final --out $(OUT)/validation-gi-final"
	$(BIN)/sharprgb palette --materials colorchecker --materials gold --materials silver \
	    --materials copper --illuminant A --illuminant FL2 --illuminant D65 \
	    --space sharp --space srgb --space acescg --format all --out-dir $(OUT)/palettes
	@echo "results under $(OUT)/: open $(OUT)/validation/index.html and $(OUT)/validation-gi/index.html"

test: setup bpy-venvs
	$(BIN)/ruff check python tests benchmarks
	$(BIN)/python -m pytest

# Headless Blender for the host tests: the PyPI bpy wheels (4.2 LTS and 5.0), one venv each
# under .venv-bpy/ (about 1.5 GB), each checked first and installed only when missing.
bpy-venvs: setup
	$(BIN)/python tests/bpy_venvs.py

# Regenerate every committed artifact (OCIO configs, LUTs, docs pictures); a test fails when
# the committed ones are stale.
artifacts: setup
	$(BIN)/sharprgb artifacts

bench: setup
	$(BIN)/python benchmarks/prefilter.py
	$(BIN)/python benchmarks/palettes.py
	$(BIN)/python benchmarks/convert.py
	$(BIN)/python benchmarks/readers.py
	$(BIN)/python benchmarks/texture.py
	$(BIN)/python benchmarks/render.py
	$(BIN)/python benchmarks/render_gi.py
	$(BIN)/python benchmarks/render_cycles.py

lint: setup
	$(BIN)/ruff check python tests benchmarks

setup: debian-packages $(STAMP)

debian-packages:
	@missing=""; \
	for p in $(DEBIAN_PACKAGES); do \
	  dpkg-query -W -f='$${Status}' $$p 2>/dev/null | grep -q "install ok installed" || missing="$$missing $$p"; \
	done; \
	if [ -n "$$missing" ]; then \
	  if [ "$$(id -u)" = 0 ]; then \
	    echo "installing Debian packages:$$missing"; \
	    apt-get update -qq && DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $$missing; \
	  else \
	    echo "missing Debian packages:$$missing"; \
	    echo "run: sudo apt-get install -y$$missing"; exit 1; \
	  fi; \
	fi
	@$(PYTHON) -c 'import sys; sys.exit(sys.version_info < (3, 11))' || \
	  { echo "sharprgb needs Python >= 3.11 (found $$($(PYTHON) --version))"; exit 1; }

$(STAMP): pyproject.toml
	$(PYTHON) -m venv $(VENV)
	$(BIN)/python -m pip install --quiet --upgrade pip
	$(BIN)/python -m pip install --quiet -e '.[test]'
	touch $(STAMP)

clean:
	rm -rf $(OUT) .pytest_cache .ruff_cache
