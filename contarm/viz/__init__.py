"""See the arm: its shape from the core's kinematics, drawn (docs/gallery.md, docs/scenes.md).

- ``record``: which recorded columns and parameters a shape needs (no plotting imports; the
  scene runner writes ``arm.json`` beside the CSV through it);
- ``shape``: backbone, actuator lines and end plates of every section from recorded ``l``,
  through the C core (``contarm.model.core.Chain``);
- ``rundata``: a run's directory (CSV + ``arm.json``) read back as arrays;
- ``snapshots``: the shape panel of a scene figure (matplotlib);
- ``animate``: MP4 and GIF of a run (``python -m contarm animate OUT_DIR``);
- ``viewer``: one self-contained HTML file with the arm in 3D (``python -m contarm view``);
- ``gallery``: one picture per scene and the README's GIF (``python -m contarm gallery``);
  the render times: ``python -m contarm bench viz`` (contarm/bench/viz.py).

Nothing here is imported by the simulation itself unless a picture is asked for.
"""
