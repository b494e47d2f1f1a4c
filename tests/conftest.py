import os

# headless MuJoCo; rerun's own analytics are off on CI (CI is set) or after `rerun analytics disable`
os.environ.setdefault("MUJOCO_GL", "disable")
