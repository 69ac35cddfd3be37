# The node test's wet plate (wet_plate.yaml) with no outlet and a domain that ends at the
# plate's foot: the fines that slide off leave the domain, lost. A scene with an anomaly, for
# the tests of where anomalies are reported.
extends: wet_plate.yaml
name: leaky_plate
outlets: []
domain: {lower: [-0.15, -0.3, -0.3], upper: [0.3, 0.3, 0.3]}
