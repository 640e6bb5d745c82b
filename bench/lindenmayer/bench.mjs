// The lindenmayer npm package on the cases of bench/lsystem_bench.cpp: prints
// one JSON object per case {case, modules, seconds} with the median of 7 runs
// of the whole derivation (construction outside the timing, as ours).
//   node bench/lindenmayer/bench.mjs /path/to/node_modules/lindenmayer
import { pathToFileURL } from 'node:url';
import { performance } from 'node:perf_hooks';

const root = process.argv[2];
const { default: LSystem } = await import(pathToFileURL(`${root}/dist/lindenmayer.esm.js`).href);

function median(xs) { const s = [...xs].sort((a, b) => a - b); return s[Math.floor(s.length / 2)]; }

function measure(name, make, n) {
  const times = [];
  let modules = 0;
  for (let k = 0; k < 7; ++k) {
    const l = make();
    const t0 = performance.now();
    l.iterate(n);
    times.push((performance.now() - t0) / 1000);
    const raw = l.getRaw();
    modules = raw.length;
  }
  console.log(JSON.stringify({ case: name, modules, seconds: median(times) }));
}

measure('plain', () => new LSystem({ axiom: 'F', productions: { F: 'F[+F]F[-F]F' } }), 8);

const R = 1.456;
measure('parametric', () => new LSystem({
  axiom: [{ symbol: 'A', params: [1] }],
  productions: {
    A: ({ part }) => {
      const s = part.params[0];
      if (!(s >= 0)) return part;
      return [{ symbol: 'F', params: [s] }, { symbol: '[' }, { symbol: '+' }, { symbol: 'A', params: [s / R] },
              { symbol: ']' }, { symbol: '[' }, { symbol: '-' }, { symbol: 'A', params: [s / R] }, { symbol: ']' }];
    },
    F: ({ part }) => [{ symbol: 'F', params: [part.params[0] * R] }],
  },
}), 16);
