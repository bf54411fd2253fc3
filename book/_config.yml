# Jupyter Book 1 (Sphinx + MyST-NB).  Jupyter Book 2 (mystmd) downloads its theme at build
# time and fails offline; see DESIGN.md.
title: "uavtraj: safe trajectory planning, reproduced"
author: uavtraj developers
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns: [_build, "**.ipynb_checkpoints", README.md]

execute:
  execute_notebooks: cache
  timeout: 3600
  allow_errors: false
  run_in_temp: false

parse:
  myst_enable_extensions: [amsmath, dollarmath, colon_fence, deflist, substitution]

bibtex_bibfiles:
  - ../references.bib

html:
  favicon: _static/favicon.svg
  use_issues_button: false
  use_repository_button: false
  home_page_in_navbar: true

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  colab_url: ""
  thebe: false

sphinx:
  extra_extensions:
    - sphinx-mathjax-offline
  local_extensions:
    uavtraj_book: _ext
  config:
    templates_path: [_templates]
    html_context:
      default_mode: light
    bibtex_reference_style: author_year
    bibtex_default_style: plain
    numfig: true
    math_numfig: true
    nb_execution_show_tb: true
    nb_merge_streams: true
    nb_render_markdown_format: myst
    html_show_sourcelink: false
    suppress_warnings: ["mystnb.unknown_mime_type"]

latex:
  latex_engine: xelatex
  use_jupyterbook_latex: false
  latex_documents:
    targetname: uavtraj-book.tex
