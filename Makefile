# uavtraj: the two commands of the README quick start.
#   make book   build the executable book (full fidelity; cached)      -> book/_build/html
#   make test   unit + property tests, then a quick smoke build of the book
# Each creates .venv when missing and installs the project (editable) with the extras it needs.

SHELL  := /bin/bash
PYTHON ?= $(shell command -v python3.11 || command -v python3)
VENV   ?= .venv
BIN    := $(VENV)/bin
PIP    := $(BIN)/python -m pip
JOBS   ?= 2
export UAVTRAJ_QUIET ?= 1
export PYDEVD_DISABLE_FILE_VALIDATION := 1

.PHONY: book test book-quick book-pdf venv clean help

help:
	@echo "make book  - build the book (book/_build/html)"
	@echo "make test  - run the tests and a quick smoke build of the book"
	@echo "make book-pdf - the book as a PDF (installs Debian's TeX Live when missing)"

$(BIN)/python:
	$(PYTHON) -m venv $(VENV)
	$(PIP) install --upgrade pip

# one stamp per set of extras; reinstall when pyproject.toml changes
$(VENV)/.installed-%: pyproject.toml | $(BIN)/python
	$(PIP) install -e '.[$(subst +,$(comma),$*)]'
	@touch $@

comma := ,

venv: $(VENV)/.installed-test+book+dask

# The notebook cache of Jupyter Book keys on cell source only: when the library changes, the
# pages must run again (the result cache of uavtraj.reproduce keeps that cheap: only targets whose
# code changed recompute).  The targets not in the cache are computed first, $(JOBS) at a time
# (`uavtraj reproduce --all`), since the pages run one after another.
define build_book
	@start=$$(date +%s); out=$(1)/_build; mkdir -p $$out; all=; \
	fp=$$($(BIN)/python -c "from uavtraj.reproduce._cache import code_fingerprint as f; print(f())"); \
	if [ "$$(cat $$out/.uavtraj-code 2>/dev/null)" != "$$fp" ]; then \
	  echo "library code changed since the last build: re-running every page"; rm -rf $$out/.jupyter_cache; all=--all; fi; \
	UAVTRAJ_PROFILE=$(2) $(BIN)/uavtraj reproduce --all --jobs $(JOBS) || \
	  echo "a target failed (above); its page shows the error"; \
	UAVTRAJ_PROFILE=$(2) $(BIN)/jupyter-book build book --path-output $(1) --builder $(or $(3),html) $$all \
	  --warningiserror --keep-going; rc=$$?; \
	[ $$rc = 0 ] && echo "$$fp" > $$out/.uavtraj-code; \
	end=$$(date +%s); echo "book ($(2) profile): $$((end-start)) s (exit $$rc)"; exit $$rc
endef

book: $(VENV)/.installed-test+book+dask
	$(call build_book,book,full)

book-quick: $(VENV)/.installed-test+book+dask
	$(call build_book,build/quick,quick)

# PDF through Sphinx's LaTeX builder (xelatex) with Debian's TeX Live -> book/_build/latex/uavtraj-book.pdf
TEX_PACKAGES := texlive-latex-recommended texlive-latex-extra texlive-fonts-recommended texlive-xetex \
	texlive-plain-generic latexmk tex-gyre fonts-freefont-otf xindy

book-pdf: $(VENV)/.installed-test+book+dask
	@command -v xelatex >/dev/null && command -v latexmk >/dev/null && command -v xindy >/dev/null || \
	  { $(SUDO) apt-get update -qq && DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq --no-install-recommends $(TEX_PACKAGES); }
	$(call build_book,book,full,pdflatex)

# Debian's chromium for the browser check of the book (tests/test_browser.py); Playwright drives it,
# no browser is downloaded.
CHROMIUM ?= /usr/bin/chromium
SUDO := $(shell [ "$$(id -u)" = 0 ] || echo sudo)

$(CHROMIUM):
	$(SUDO) apt-get update -qq
	DEBIAN_FRONTEND=noninteractive $(SUDO) apt-get install -y -qq chromium

# The tests and the quick book share one result cache (keyed by code), so that no target is
# computed twice in one `make test`.
TEST_CACHE := $(CURDIR)/build/test-cache

test: $(VENV)/.installed-test+book+dask | $(CHROMIUM)
	UAVTRAJ_TEST_CACHE=$(TEST_CACHE) $(BIN)/python -m pytest -n $(JOBS) --dist loadgroup -m "not book"
	UAVTRAJ_CACHE=$(TEST_CACHE) $(MAKE) --no-print-directory book-quick
	UAVTRAJ_CHROMIUM=$(CHROMIUM) $(BIN)/python -m pytest -m book

clean:
	rm -rf book/_build build .pytest_cache
