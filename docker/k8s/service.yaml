# The pods of deployment.yaml behind one cluster address, port 80.
apiVersion: v1
kind: Service
metadata:
  name: connect2d
  labels:
    app.kubernetes.io/name: connect2d
    app.kubernetes.io/component: server
spec:
  type: ClusterIP
  selector:
    app.kubernetes.io/name: connect2d
    app.kubernetes.io/component: server
  ports:
    - name: http
      port: 80
      targetPort: http
      protocol: TCP
