"""Closed-loop simulation: engine, packing, results (DESIGN "sim")."""
