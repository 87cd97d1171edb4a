# Voluntary disruptions (node drains, upgrades) take down one pod at a time.
apiVersion: policy/v1
kind: PodDisruptionBudget
metadata:
  name: connect2d
  labels:
    app.kubernetes.io/name: connect2d
    app.kubernetes.io/component: server
spec:
  maxUnavailable: 1
  selector:
    matchLabels:
      app.kubernetes.io/name: connect2d
      app.kubernetes.io/component: server
