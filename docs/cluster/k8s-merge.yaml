# Joins the shards of k8s-sweep.yaml (apply it once that job is complete; see there).
apiVersion: batch/v1
kind: Job
metadata:
  name: rov-merge
spec:
  completions: 1
  backoffLimit: 2
  template:
    spec:
      restartPolicy: Never
      containers:
        - name: merge
          image: rov-sim:latest
          env:
            - name: SHARDS
              value: "16"
            - name: SPEC
              value: /data/spec.json
            - name: WORK
              value: /data/shards
            - name: OUT
              value: /data/map.csv
          command: ["/bin/sh", "-c"]
          args:
            - |
              set -eu
              files=""
              k=0
              while [ "$k" -lt "$SHARDS" ]; do files="$files $WORK/shard-$k.csv"; k=$((k + 1)); done
              exec rov-sim merge --spec "$SPEC" --out "$OUT" $files
          volumeMounts:
            - {name: data, mountPath: /data}
      volumes:
        - name: data
          persistentVolumeClaim: {claimName: rov-sweep-data}
