"""Prints `name==version` for every wheel-installed distribution of this interpreter.

`pip freeze` also lists the .egg-info records that rosidl builds into the ros-* wheels
(rclpy, std_msgs, ...): they are not PyPI distributions (rclpy's even carries an older
version than its wheel), so a lock file built from it would pin names pip never installs.
"""

from importlib import metadata

SKIP = {"dem-twin", "dem-twin-msgs"}  # built from this repository, never from an index


def main() -> None:
    pins = {}
    for dist in metadata.distributions():
        location = getattr(dist, "_path", None)
        name = dist.metadata["Name"]
        if location is None or location.suffix != ".dist-info" or name.lower() in SKIP:
            continue
        pins[name.lower()] = f"{name}=={dist.version}"
    for key in sorted(pins):
        print(pins[key])


if __name__ == "__main__":
    main()
