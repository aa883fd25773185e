# The porepack user guide. Build: pip install -e ".[docs]" && mkdocs build --strict
# Every ```python exec="on"``` block runs at build time (markdown-exec), so the figures are
# drawn by porepack itself and the examples cannot rot; the CLI reference is the --help of
# the installed command and the API reference is generated from the docstrings.
site_name: porepack
site_description: Sequential deposition of disks and the porosity of granular packs
docs_dir: docs
site_dir: site
strict: true
exclude_docs: |
  snippets/
  hooks/

nav:
  - Home: index.md
  - User guide:
      - Quickstart: guide/quickstart.md
      - "The method, rule by rule": guide/rules.md
      - "The PSD and why 1/r²": guide/psd.md
      - Measured PSDs (sieve tables): guide/sieve.md
      - "Sands: phi units and graphic statistics": guide/sands.md
      - The porosity window: guide/porosity.md
      - Export to PoreSpy and ParaView: guide/export.md
      - "Spheres in 3D": guide/spheres.md
      - Films of the deposition: guide/films.md
      - "Permeability and pore structure": guide/flow.md
  - Reports:
      - Method reference: method.md
      - The engine cross-check: validation.md
      - The paper reproduction: study.md
      - Benchmarks: benchmarks.md
      - Bad input: bad-input.md
      - Stress tests: stress.md
  - Design:
      - Architecture: architecture.md
      - "Spheres: the 3D rule (design)": spheres-design.md
      - "Collective settling (design)": collective-design.md
      - "Spheres through Bullet (design)": engine3d-design.md
      - "Spheres through MuJoCo (design)": engine3d-mujoco.md
      - "Grains through a DEM, LAMMPS (design)": dem-design.md
      - "Films: paths and pores (design)": films.md
      - "Flow: permeability (design)": flow-design.md
      - "Broad size distributions (design)": broad-psd-design.md
  - Reference:
      - Command line: reference/cli.md
      - Python API: reference/api.md

theme:
  name: material
  font: false
  features:
    - navigation.sections
    - content.code.copy

hooks:
  - docs/hooks/repo_links.py

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
  - pymdownx.superfences
  - pymdownx.details

plugins:
  - search
  - markdown-exec
  - mkdocstrings:
      handlers:
        python:
          paths: [.]
          options:
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            members_order: source
            merge_init_into_class: true
            show_if_no_docstring: false
            filters: ["!^_"]

validation:
  nav:
    omitted_files: info
    not_found: warn
  links:
    not_found: warn
    anchors: warn
    absolute_links: warn
    unrecognized_links: warn
