#!/usr/bin/env python3
"""The one-view runs of raw data against the truth (docs/algorithm.md,
"Short true aspects"): for each cache written by
`cargo run --release --example tune_builder -- render ...`, every raw run of
one site, grouped by its neighbours (AxA: both of one class; AxB: different;
"anch": both neighbours >= 2 sites) and by where its class is established
("own": a run >= 2 in its object, "mb": elsewhere in the model base, "none"),
with how often the raw label is right and how often the truth is the left
or right neighbour's class.
Usage: scripts/short-runs.py CACHE.json...
"""
import json,sys,collections
def runs(seq):
    n=len(seq); 
    # circular runs: start at a change
    st=[i for i in range(n) if seq[i]!=seq[i-1]]
    if not st: return [(0,n,seq[0])]
    out=[]
    for k,s in enumerate(st):
        e=st[(k+1)%len(st)]
        L=(e-s)%n or n
        out.append((s,L,seq[s]))
    return out
for f in sys.argv[1:]:
    sets=json.load(open(f))
    stat=collections.Counter()
    for mb in sets:
        allruns={}
        objs=[]
        for o in mb:
            raw=[tuple(x) if x is not None else None for x in o['sites']]
            tr=[tuple(x) for x in o['truth']]
            rr=runs(raw); objs.append((raw,tr,rr))
            for s,L,c in rr: allruns[c]=max(allruns.get(c,0),L)
        for raw,tr,rr in objs:
            n=len(raw); own={}
            for s,L,c in rr: own[c]=max(own.get(c,0),L)
            for k,(s,L,c) in enumerate(rr):
                if L!=1: continue
                l=rr[k-1]; r=rr[(k+1)%len(rr)]
                same = 'AxA' if l[2]==r[2] else 'AxB'
                lv=l[1]>=2; rv=r[1]>=2
                ctx = same+('anch' if lv and rv else 'short')
                key=(ctx, 'own' if own.get(c,0)>=2 else ('mb' if allruns.get(c,0)>=2 else 'none'))
                ok = raw[s]==tr[s]
                alt = 'L' if tr[s]==l[2] else ('R' if tr[s]==r[2] else 'other')
                stat[key+(ok,)]+=1
                stat[key+('alt',alt)]+=1
    print(f)
    keys=sorted(set(k[:2] for k in stat))
    for k in keys:
        t=stat[k+(True,)]; fa=stat[k+(False,)]
        print('  %-14s %-5s raw right %4d wrong %4d (%.0f%% right)  truth=L %d R %d other %d'%(k[0],k[1],t,fa,100*t/max(1,t+fa),stat[k+('alt','L')],stat[k+('alt','R')],stat[k+('alt','other')]))
