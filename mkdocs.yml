# The srwnn documentation site: `pip install '.[docs]' && mkdocs build --strict`
# (warnings are errors: a broken internal link, a missing page or anchor, a docstring that
# does not parse fails the build). The pages are docs/*.md as they are; the API reference,
# the command-line reference and the examples page are generated from the code by
# docs/_site/hooks.py.
site_name: srwnn
site_description: Design, verify and export neural-network adaptive backstepping controllers
site_dir: build/site
docs_dir: docs
strict: true
theme:
  name: readthedocs
  navigation_depth: 3
exclude_docs: |
  /_site/
hooks:
  - docs/_site/hooks.py
validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
markdown_extensions:
  - toc:
      permalink: true
  - tables
  - fenced_code
  - admonition
  # the derivation's LaTeX ($...$, $$...$$) passes through untouched for MathJax
  - pymdownx.arithmatex:
      generic: true
extra_css:
  - assets/extra.css
extra_javascript:
  - assets/mathjax.js
  - https://cdn.jsdelivr.net/npm/mathjax@3/es5/tex-mml-chtml.js
plugins:
  - search
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          # srwnn laid out as installed (docs/_site/hooks.py links symbolic/, numeric/,
          # verification/ into one tree): static analysis, nothing is imported
          paths: [build/docs-src]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            show_signature_annotations: true
            separate_signature: true
            members_order: source
            filters: ["!^_"]
nav:
  - Home: index.md
  - Getting started: getting-started.md
  - User guide: user-guide.md
  - Architecture: architecture.md
  - Theory and verification:
      - Derivation: derivation.md
      - Verification: verification.md
      - Notes on the paper: paper-notes.md
      - Robust modifications: robust-modifications.md
      - Certificate of the sampled loop: sampled-certificate.md
      - Any order (strict feedback): strict-feedback.md
  - Vehicles and comparison:
      - Plants and manoeuvres: plants.md
      - Controller comparison: compare.md
      - Tuning: tuning.md
  - Export:
      - C controller: c-controller.md
      - FMI co-simulation (FMU): fmu.md
  - Figures of srwnn reproduce: reproduction/report.md
  - Examples: examples.md
  - Reference:
      - Python API: reference/api.md
      - Command line: reference/cli.md
