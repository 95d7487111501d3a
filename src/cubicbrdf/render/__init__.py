"""Rendering: the one GL context factory, scenes, the GL and CPU renderers, comparisons."""
