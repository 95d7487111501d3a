"""The web explorer: a static page that shows every lobe model live, and a small local server.

Modules: :mod:`cubicbrdf.explorer.page` (the site's files, made from the
package's sources), :mod:`cubicbrdf.explorer.server` (the loopback-only
server), :mod:`cubicbrdf.explorer.threejs` (the three.js patch, made by :mod:`cubicbrdf.glsl.threejs`). The
command line is ``cubicbrdf explore`` (docs/explorer.md).
"""
