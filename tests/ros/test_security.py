"""DDS-Security: the Fast DDS that the ROS wheels install is built without it (RELIABILITY.md),
so a node asked to run secured must refuse to start rather than run open."""

import subprocess
import sys

from .test_msgs_roundtrip import next_domain_id, ros_env


def test_a_node_asked_for_enforced_security_refuses_to_run_unsecured(tmp_path):
    keystore = tmp_path / "keystore"
    (keystore / "enclaves" / "dem_twin").mkdir(parents=True)
    env = ros_env(tmp_path, next_domain_id())
    env.update(
        ROS_SECURITY_ENABLE="true",
        ROS_SECURITY_STRATEGY="Enforce",
        ROS_SECURITY_KEYSTORE=str(keystore),
    )
    command = [sys.executable, "-m", "dem_twin.ros.node", "--ros-args", "--enclave", "/dem_twin"]
    command += ["-p", "autostart:=false"]
    done = subprocess.run(command, env=env, capture_output=True, text=True, timeout=120)
    assert done.returncode == 3, done.stdout + done.stderr
    assert "doesn't have the security libraries" in done.stderr
    assert "does not run unsecured" in done.stderr
