"""Files in and out: scene files (TOML, Python scripts, glTF), images, video."""
