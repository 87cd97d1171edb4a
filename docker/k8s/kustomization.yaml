# The service: kubectl apply -k docker/k8s. The video Job (video-job.yaml) is applied on its own,
# once per video: kubectl apply -f docker/k8s/video-job.yaml
apiVersion: kustomize.config.k8s.io/v1beta1
kind: Kustomization
resources:
  - deployment.yaml
  - service.yaml
  - hpa.yaml
  - pdb.yaml
