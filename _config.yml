# Jupyter Book 1 configuration: `jupyter-book build .` (see scripts/run).
title: The Bench Dragon
author: The dragon_lib authors
copyright: "2026"
logo: ""
only_build_toc_files: true
exclude_patterns:
  - .venv
  - .nbmake
  - _build
  - "**/.ipynb_checkpoints"
  - ".*"                     # hidden folders: .pytest_cache, .hypothesis, .ruff_cache, ...
  - ".*/**"
  - "**/.*"
  - notes
  - tests
  - benchmarks
  - README.md

execute:
  execute_notebooks: force   # every chapter runs on every build
  raise_on_error: true       # a failing cell fails the build
  timeout: 300              # per cell; every cell here takes seconds

parse:
  myst_enable_extensions:
    - amsmath
    - colon_fence
    - deflist
    - dollarmath

sphinx:
  extra_extensions:
    - sphinx_exercise
  local_extensions:            # book/_ext (see their docstrings)
    offline_assets: book/_ext  # MathJax, RequireJS, the widget manager, Font Awesome: no CDN
    kernel_poll: book/_ext     # a missed wake-up made widget cells wait a whole timeout
    parallel_read: book/_ext   # chapters executed in parallel (scripts/build_book.py)
    notebooks: book/_ext       # each chapter's executed notebook, cleaned, in its download menu
    section_search: book/_ext  # search results by section, also from file:// (search.html)
  config:
    # served from the book (offline_assets fetches them from npm at pinned versions)
    mathjax_path: vendor/mathjax/tex-mml-chtml.js
    nb_ipywidgets_js:
      vendor/requirejs/require.js: {}
      widgets-offline.js: {}   # book/_static: where the manager's fonts are; MathJax 3 for its labels
      vendor/html-manager/embed-amd.js: {}
    nb_execution_show_tb: true
    numfig: true
    numfig_secnum_depth: 1     # Fig. 3.2, (3.4): numbered within each chapter
    math_numfig: true
    html_static_path: ["book/_static"]
    html_css_files: ["dragon.css"]
    html_js_files: ["dragon-pages.js"]  # figures open at full size; animations print as strips
    # the theme's colour mode before the reader picks one (pydata-sphinx-theme reads it
    # from the page's context; unset, a first visit logs "Got invalid theme mode")
    html_context:
      default_mode: auto

html:
  use_edit_page_button: false
  use_repository_button: false
  use_issues_button: false
  home_page_in_navbar: true

launch_buttons:
  notebook_interface: classic
  binderhub_url: ""
  jupyterhub_url: ""
  thebe: false
  colab_url: ""
