# The documentation site: `make docs` (tools/build_docs.py stages docs/, the executed tutorial,
# the gallery and the API reference pages into build/docs-src, then builds build/site, strict).
site_name: luciole
site_description: Real-time local illumination (Phong) and stylized 3D rendering for Python.
docs_dir: build/docs-src
site_dir: build/site
use_directory_urls: false  # the built site opens from the file system (build/site/index.html)
strict: true

theme:
  name: material
  features:
    - navigation.sections
    - navigation.top
    - content.code.copy
    - search.highlight
  palette:
    - scheme: default
      primary: deep purple
      accent: amber

plugins:
  - search
  - awesome-nav  # the order: docs/.nav.yml; pages added to docs/ appear without editing it
  - mkdocs-jupyter:
      include: ["tutorial.ipynb"]
      execute: false  # executed by tools/build_docs.py with nbclient before the build
      include_source: true
      include_requirejs: false
      cache_dir: build/.cache/mkdocs-jupyter  # not the default .cache/ of the checkout
  - mkdocstrings:
      default_handler: python
      handlers:
        python:
          paths: [src]
          options:
            extensions:
              - tools/griffe_sphinx_roles.py:SphinxRoles
            docstring_style: numpy
            show_source: false
            show_root_heading: true
            show_root_full_path: false
            show_signature_annotations: true
            separate_signature: true
            merge_init_into_class: true
            members_order: source
            filters: ["!^_"]
            heading_level: 2

markdown_extensions:
  - admonition
  - attr_list
  - tables
  - toc:
      permalink: true
      slugify: !!python/object/apply:pymdownx.slugs.slugify {kwds: {case: lower}}  # GitHub's anchors
  - pymdownx.highlight
  - pymdownx.superfences

validation:
  omitted_files: warn
  absolute_links: warn
  unrecognized_links: warn
  anchors: warn
