# One experiment spread over pods: an Indexed Job whose pod i runs shard i of N of the
# document against the planner Service (whose replicas the HPA scales with the load), and
# writes its cells to a shared volume; `panda-planner experiment merge` joins the shards.
# Not in kustomization.yaml: a Job runs once and its pod template cannot be changed, so it
# is applied on its own, per experiment:
#
#   kubectl create configmap panda-planner-experiment \
#       --from-file=experiment.json=experiments/report-3-2.json
#   kubectl apply -f deploy/k8s/experiment-job.yaml
#
# N appears three times: completions, parallelism and the `--shard` argument.
apiVersion: v1
kind: PersistentVolumeClaim
metadata:
  name: panda-planner-experiment-results
  labels:
    app.kubernetes.io/name: panda-planner-experiment
spec:
  # Pods on several nodes write to it at once.
  accessModes: ["ReadWriteMany"]
  resources:
    requests:
      storage: 1Gi
---
apiVersion: batch/v1
kind: Job
metadata:
  name: panda-planner-experiment
  labels:
    app.kubernetes.io/name: panda-planner-experiment
spec:
  completionMode: Indexed
  completions: 4
  parallelism: 4
  # A shard is a pure function of the document and its index: a failed pod is run again
  # on its own, the other shards' results stand.
  backoffLimitPerIndex: 2
  ttlSecondsAfterFinished: 86400
  template:
    metadata:
      labels:
        app.kubernetes.io/name: panda-planner-experiment
    spec:
      restartPolicy: Never
      securityContext:
        runAsNonRoot: true
        runAsUser: 10001
        runAsGroup: 10001
        # The results volume is writable by the image's user.
        fsGroup: 10001
        seccompProfile:
          type: RuntimeDefault
      containers:
        - name: shard
          image: panda-planner:0.1.0
          imagePullPolicy: IfNotPresent
          # The image's entrypoint is the panda-planner binary.
          args:
            - experiment
            - /experiment/experiment.json
            - --server
            - http://panda-planner:80
            - --shard
            - $(JOB_COMPLETION_INDEX)/4
            - --concurrency
            - "2"
            - --out
            - /results/shard-$(JOB_COMPLETION_INDEX).jsonl
          env:
            # The Job controller sets it unless the template does; naming it here makes
            # the $(...) expansion in args explicit.
            - name: JOB_COMPLETION_INDEX
              valueFrom:
                fieldRef:
                  fieldPath: metadata.annotations['batch.kubernetes.io/job-completion-index']
          # The pod only streams: the plans run on the Service's pods.
          resources:
            requests:
              cpu: 100m
              memory: 32Mi
            limits:
              cpu: 500m
              memory: 128Mi
          volumeMounts:
            - name: document
              mountPath: /experiment
              readOnly: true
            - name: results
              mountPath: /results
          securityContext:
            allowPrivilegeEscalation: false
            readOnlyRootFilesystem: true
            capabilities:
              drop: ["ALL"]
      volumes:
        - name: document
          configMap:
            name: panda-planner-experiment
            items:
              - key: experiment.json
                path: experiment.json
        - name: results
          persistentVolumeClaim:
            claimName: panda-planner-experiment-results
