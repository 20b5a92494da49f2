# Kubernetes Indexed Job: renders a recorded crowd (`crowdsynth simulate --out`) as 8 shares, one
# pod per completion index (JOB_COMPLETION_INDEX), through tools/farm/render-share, the same
# mapping (tools/farm/frame-range) as the Slurm array. The image is one with crowdsynth on PATH
# and this repository's tools/farm/ at /opt/crowdsynth/tools/farm (docs/farm.md shows how to build
# it); the volume "farm" holds the state file and receives the frames.
#   kubectl apply -f tools/farm/render-indexed-job.yaml
# completions = parallelism = COUNT must match the 2nd argument of render-share; FRAMES (600) the
# recording's frame count.
apiVersion: batch/v1
kind: Job
metadata:
  name: crowdsynth-render
spec:
  completionMode: Indexed
  completions: 8
  parallelism: 8
  backoffLimit: 16
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: render
          image: crowdsynth:latest
          imagePullPolicy: IfNotPresent
          env:
            - name: COUNT
              value: "8"
            - name: FRAMES
              value: "600"
          command: ["/bin/bash", "-c"]
          args:
            - >-
              exec /opt/crowdsynth/tools/farm/render-share "$JOB_COMPLETION_INDEX" "$COUNT" "$FRAMES"
              /farm/march.state /farm/frames --width 1920 --height 1080 --png-threads 4
          resources:
            requests:
              cpu: "4"
              memory: 4Gi
          volumeMounts:
            - name: farm
              mountPath: /farm
      volumes:
        - name: farm
          persistentVolumeClaim:
            claimName: crowdsynth-farm
