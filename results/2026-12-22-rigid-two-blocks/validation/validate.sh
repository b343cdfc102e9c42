# the candidate on the rigid body's validation sets
scripts/validate.sh rigid out/rigid-2b 2b /tmp/s/validation
