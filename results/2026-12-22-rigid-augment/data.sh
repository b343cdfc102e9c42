# the rigid sets on a fresh VM (2026-12-22): the same checksums as the shipped model's data
scripts/make-sets.sh rigid
