#!/usr/bin/env python3
"""Medians (and means) of SIL-RRT*'s and BiRRT*'s per-plan records on issue 18's
time cell: the (workspace, scenario, seed) plans both solve where BiRRT* needs
more than 100 samples. Reads `silrrt evaluate --records FILE` (JSON).

    python3 cell_medians.py RECORDS.json
"""
import gzip
import json,sys,statistics as st
opener = gzip.open if sys.argv[1].endswith('.gz') else open
r=json.load(opener(sys.argv[1], 'rt'))
by={}
for x in r: by.setdefault((x['workspace'],x['scenario'],x['seed']),{})[x['planner']]=x
keys=['samples','decodes','nodes','collision_checks','decode_ms','encode_ms','time_ms']
rows={'sil-rrt-star':[], 'birrt-star':[]}
for k,v in by.items():
    b=v.get('birrt-star'); s=v.get('sil-rrt-star')
    if b and s and b['solved'] and s['solved'] and b['samples']>100:
        rows['sil-rrt-star'].append(s); rows['birrt-star'].append(b)
print('cell problems',len(rows['birrt-star']))
for p,xs in rows.items():
    print(p, ' '.join(f"{k}={st.median([x.get(k,0) or 0 for x in xs]):.3f}" for k in keys))
    print('  mean', ' '.join(f"{k}={st.mean([x.get(k,0) or 0 for x in xs]):.3f}" for k in keys))
