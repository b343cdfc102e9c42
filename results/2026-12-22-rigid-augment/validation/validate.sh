# the candidate on the rigid body's validation sets
scripts/validate.sh rigid out/rigid-aug aug /tmp/s/validation
