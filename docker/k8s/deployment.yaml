# connect2d-server pods. Configuration comes from the environment (see connect2d-server --help);
# the image already sets CONNECT2D_HOST=0.0.0.0, CONNECT2D_PORT=8080 and CONNECT2D_LOG_FORMAT=json,
# repeated here so that the manifest reads on its own.
apiVersion: apps/v1
kind: Deployment
metadata:
  name: connect2d
  labels:
    app.kubernetes.io/name: connect2d
    app.kubernetes.io/component: server
spec:
  replicas: 2
  selector:
    matchLabels:
      app.kubernetes.io/name: connect2d
      app.kubernetes.io/component: server
  strategy:
    type: RollingUpdate
    rollingUpdate:
      maxUnavailable: 0
      maxSurge: 1
  template:
    metadata:
      labels:
        app.kubernetes.io/name: connect2d
        app.kubernetes.io/component: server
      annotations:
        # Each pod's own counters, scraped directly (the Service balances, so /metrics through it
        # would be a random pod's).
        prometheus.io/scrape: "true"
        prometheus.io/port: "8080"
        prometheus.io/path: /metrics
    spec:
      # Above the preStop pause plus CONNECT2D_DRAIN_TIMEOUT (5 s + 10 s): requests in flight finish
      # before the kubelet sends SIGKILL.
      terminationGracePeriodSeconds: 30
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: connect2d
          image: connect2d:0.1.0
          imagePullPolicy: IfNotPresent
          ports:
            - name: http
              containerPort: 8080
              protocol: TCP
          env:
            - name: CONNECT2D_HOST
              value: "0.0.0.0"
            - name: CONNECT2D_PORT
              value: "8080"
            - name: CONNECT2D_LOG_FORMAT
              value: json
            - name: CONNECT2D_DRAIN_TIMEOUT
              value: "10"
            # One worker per CPU of the limit, not per core of the node.
            - name: CONNECT2D_THREADS
              valueFrom:
                resourceFieldRef:
                  resource: limits.cpu
                  divisor: "1"
            - name: CONNECT2D_MAX_BODY_BYTES
              value: "16777216"
            # Optional bearer token: create the Secret to require it.
            - name: CONNECT2D_TOKEN
              valueFrom:
                secretKeyRef:
                  name: connect2d
                  key: token
                  optional: true
          resources:
            requests:
              cpu: 500m
              memory: 256Mi
            limits:
              cpu: "2"
              memory: 1Gi
          # /readyz turns 503 as soon as the daemon starts draining, so the pod leaves the Service.
          readinessProbe:
            httpGet:
              path: /readyz
              port: http
            periodSeconds: 5
            timeoutSeconds: 2
            failureThreshold: 2
          livenessProbe:
            httpGet:
              path: /healthz
              port: http
            initialDelaySeconds: 5
            periodSeconds: 10
            timeoutSeconds: 2
            failureThreshold: 3
          lifecycle:
            # Endpoints are removed asynchronously: keep serving for a moment after the pod is
            # marked terminating, so that nothing is routed to a daemon that has stopped accepting.
            preStop:
              exec:
                command: ["sleep", "5"]
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            privileged: false
            capabilities:
              drop: ["ALL"]
