# The most an early stop at steady state could save (issue 16): per simulation of a store, the
# step from which the `steady` stage calls it steady (the whole run when it is not), over the
# run length, per box. Usage: python benches/peers/steady_early_stop_bound.py STORE
import glob, json, sys, collections
import pyarrow.parquet as pq
store = sys.argv[1]
by_box = collections.defaultdict(list)
for pqf in glob.glob(f'{store}/objects/*/*.parquet'):
    md = pq.read_metadata(pqf).metadata or {}
    if md.get(b'celltopo.stage') != b'steady': continue
    task = json.load(open(pqf[:-8] + '.json'))
    hw = task['preimage']['params']['half_width']
    for r in pq.read_table(pqf).to_pylist():
        last = r['steps'][-1]
        by_box[hw].append((r['steady_from'] if r['steady'] else last) / last)
for hw, v in sorted(by_box.items()):
    steady = sum(1 for x in v if x < 1)
    print(f"half_width {hw}: {len(v)} simulations, {steady} steady by the end; "
          f"mean fraction of the run needed {sum(v)/len(v):.3f} (saving {1-sum(v)/len(v):.1%})")
