"""Plots of rollouts and root loci (matplotlib, headless)."""
