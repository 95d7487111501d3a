"""Use an installed wheel (argv[1]: its site folder): import from it, export, build the site.

Fails (non-zero exit, one line) when the import resolves elsewhere or a data file is missing.
"""

import subprocess
import sys
from pathlib import Path

site, wheel = Path(sys.argv[1]).resolve(), sys.argv[2]
import cubicbrdf  # noqa: E402  (after the path is known)
from cubicbrdf.explorer.page import site_files  # noqa: E402
from cubicbrdf.glsl.export import EXPORT_FORMATS, export_source  # noqa: E402

if site not in Path(cubicbrdf.__file__).resolve().parents:
    sys.exit(f"check_wheel: cubicbrdf imported from {cubicbrdf.__file__}, not from the wheel in {site}")
sizes = {fmt: len(export_source("all" if fmt in ("javascript", "threejs") else "combined", fmt))
         for fmt in EXPORT_FORMATS}
files = site_files()
data = [p for p in (site / "cubicbrdf").rglob("*") if p.suffix in (".glsl", ".tmpl", ".c", ".h", ".js")]
cli = subprocess.run([sys.executable, "-m", "cubicbrdf", "export", "--format", "glsl", "--model", "all"],
                     capture_output=True, text=True)
if cli.returncode != 0 or "cubicbrdf_" not in cli.stdout:
    sys.exit(f"check_wheel: 'cubicbrdf export' from the wheel failed: {cli.stderr.strip()}")
print(f"check_wheel: {Path(wheel).name}: {len(EXPORT_FORMATS)} export formats "
      f"({min(sizes.values())}-{max(sizes.values())} bytes), explorer site {len(files)} files, "
      f"{len(data)} shader/source data files")
