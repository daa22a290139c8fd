# Fragment: the evalctl runner layout every image shares. runners/<algo>/ →
# /opt/runner (entry point /opt/runner/run), runners/common/ → /opt/common, so
# a runner's `../common` resolves as in the repository. Headless environment.
COPY runners/common/ /opt/common/
ENV QT_QPA_PLATFORM=offscreen PYTHONUNBUFFERED=1 MPLBACKEND=Agg
