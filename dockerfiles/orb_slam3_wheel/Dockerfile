# The built-in ORB-SLAM3 (monocular / RGB-D) image, buildable with no registry:
# FROM the debootstrap base (`evalctl images bootstrap`), wheels from the build
# context (see context.yaml), no network at run time.
FROM evalctl/base:bookworm
# evalctl-include: debian-python-runtime.dockerfile
COPY wheels/ /opt/wheels/
# --no-index: only the pinned wheels of the context, nothing from the network.
RUN python3 -m venv /opt/venv \
 && /opt/venv/bin/pip install --no-cache-dir --no-index --no-deps /opt/wheels/*.whl \
 && /opt/venv/bin/python -c "import pyorbslam3, cv2, numpy, yaml" \
 && rm -rf /opt/wheels
COPY vocab/ORBvoc.txt /opt/vocab/ORBvoc.txt
COPY runners/common/ /opt/common/
COPY runners/orb_slam3/ /opt/runner/
RUN chmod 0755 /opt/runner/run && chmod -R a+rX /opt/runner /opt/common /opt/vocab /opt/venv
# The runner re-executes itself under $EVALCTL_VENV and reads the vocabulary
# from $EVALCTL_ORB_VOCAB (runners/orb_slam3/run).
ENV EVALCTL_VENV=/opt/venv \
    EVALCTL_ORB_VOCAB=/opt/vocab/ORBvoc.txt \
    QT_QPA_PLATFORM=offscreen \
    PYTHONUNBUFFERED=1
ENTRYPOINT ["/opt/runner/run"]
