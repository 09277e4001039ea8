"""Analysis of closed-loop runs: finite-time bounds (``bounds``), Lyapunov functions
(``lyapunov``) and metrics. Import the submodules directly."""
