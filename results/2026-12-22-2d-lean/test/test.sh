# the chosen candidate's one run on the 2D test sets
scripts/validate.sh 2d out/2d-b b /tmp/s/test test
