# Site order (mkdocs-awesome-nav). Pages not named here are listed by the "*" pattern, so a
# new docs/*.md page shows up without editing this file.
nav:
  - index.md
  - getting-started.md
  - tutorial.ipynb
  - gallery.md
  - Guides:
      - scene-files.md
      - effects.md
      - viewer.md
      - notebooks.md
      - glob: "*.md"
        ignore_no_matches: true
  - reference
  - architecture.md
