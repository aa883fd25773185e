"""The benchmark harness of porepack: measurements of the package, not part of it.

The wheel does not install this package (``[tool.setuptools.packages.find]`` includes
``porepack*`` only); it runs from a source checkout, by path (``python
benchmarks/bench_study.py ...``) or as a module (``python -m benchmarks.bench_study ...``),
and the tests import it from the repository root. It holds the benchmark study
(`benchmarks.parts` with its timers in `benchmarks.harness` and figures in
`benchmarks.figures`), the 3D error study (`benchmarks.error3d`), Zick & Homsy's cubic array
(`benchmarks.cubic`), the figures of the engine validation campaigns
(`benchmarks.campaign_figures`) and the scripts ``bench_*.py`` that write the tables of
``docs/benchmarks.md``.
"""
