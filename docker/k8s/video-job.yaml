# Boundaries of a long video, split across pods by frame range: pod k of PARTS processes frames
# [k * TOTAL_FRAMES / PARTS, (k + 1) * TOTAL_FRAMES / PARTS) with `connect2d video --start --end`
# and writes OUT_DIR/part-000k.ndjson. The parts concatenated in name order are the whole video's
# NDJSON, one line per frame, in frame order:
#
#   kubectl apply -f docker/k8s/video-job.yaml
#   kubectl wait --for=condition=complete job/connect2d-video --timeout=24h
#   cat /results/part-*.ndjson > video.ndjson     # on the results volume
#
# The image is the Dockerfile's video stage (docker build --target video -t connect2d-video:0.1.0).
# Set VIDEO and TOTAL_FRAMES for the video (ffprobe -count_packets gives the frame count), and keep
# PARTS equal to spec.completions. Every part starts its background model from the median of
# frames spread over the whole video, so the parts agree with a single run at their seams. That
# estimate reads frames across the whole video (seconds on a long one), so it is made once and
# shared as OUT_DIR/background.png: a pod that finds no such file makes it (written under a
# temporary name and renamed; pods starting together write the same bytes), the others read it.
# To spare even the first pods, make it before applying the Job:
#
#   connect2d video /data/in/video.mp4 --save-background /data/out/background.png
apiVersion: batch/v1
kind: Job
metadata:
  name: connect2d-video
  labels:
    app.kubernetes.io/name: connect2d
    app.kubernetes.io/component: video
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 4
  backoffLimit: 8
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: connect2d
        app.kubernetes.io/component: video
    spec:
      restartPolicy: Never
      automountServiceAccountToken: false
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: video
          image: connect2d-video:0.1.0
          imagePullPolicy: IfNotPresent
          command: ["/bin/sh", "-c"]
          # JOB_COMPLETION_INDEX is set by Kubernetes for Indexed Jobs. A part is written under a
          # temporary name and renamed when complete, so a retried pod never leaves half a part.
          args:
            - |
              set -eu
              i="$JOB_COMPLETION_INDEX"
              start=$(( i * TOTAL_FRAMES / PARTS ))
              end=$(( (i + 1) * TOTAL_FRAMES / PARTS ))
              part="$OUT_DIR/part-$(printf '%04d' "$i").ndjson"
              if [ "$start" -ge "$end" ]; then
                : > "$part"
                exit 0
              fi
              background="$OUT_DIR/background.png"
              if [ ! -f "$background" ]; then
                connect2d video "$VIDEO" --save-background "$background" --quiet
              fi
              connect2d video "$VIDEO" --out "$part.partial" --start "$start" --end "$end" \
                --background "$background" --threads "$THREADS" --quiet
              mv "$part.partial" "$part"
          env:
            - name: VIDEO
              value: /data/in/video.mp4
            - name: TOTAL_FRAMES
              value: "120000"
            - name: PARTS
              value: "8"
            - name: OUT_DIR
              value: /data/out
            # One frame in flight per CPU of the limit, not per core of the node.
            - name: THREADS
              valueFrom:
                resourceFieldRef:
                  resource: limits.cpu
                  divisor: "1"
          resources:
            requests:
              cpu: "2"
              memory: 1Gi
            limits:
              cpu: "2"
              memory: 2Gi
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            privileged: false
            capabilities:
              drop: ["ALL"]
          volumeMounts:
            - name: videos
              mountPath: /data/in
              readOnly: true
            - name: results
              mountPath: /data/out
            - name: tmp
              mountPath: /tmp
      volumes:
        - name: videos
          persistentVolumeClaim:
            claimName: connect2d-videos
            readOnly: true
        - name: results
          persistentVolumeClaim:
            claimName: connect2d-results
        - name: tmp
          emptyDir: {}
